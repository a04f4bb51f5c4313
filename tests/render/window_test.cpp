// Window mode: a real GLFW window on a display (ctest runs this binary under xvfb-run with
// openbox as window manager: with_window_manager.sh), drawn through the same renderer as
// headless mode; resizing and minimising never crash, and a minimised window draws nothing.
#include <cstdio>
#include <cstdlib>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/window.h"
#include "halogen/render/vk_owned.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::render {
namespace {

// with_window_manager.sh says a window manager runs (HALOGEN_WINDOW_MANAGER): minimise and
// restore requests must then take effect. Without one (a bare Xvfb) they are no-ops.
bool window_manager_expected() { return std::getenv("HALOGEN_WINDOW_MANAGER") != nullptr; }

// Waits (pumping events, up to a second) until the window's minimised state is `minimised`.
bool wait_until_minimised(Window& window, bool minimised) {
  for (int k = 0; k < 100 && window.minimized() != minimised; ++k) glfwWaitEventsTimeout(0.01);
  return window.minimized() == minimised;
}

// A context with a swapchain and the validation layer, a window and a renderer for it.
struct WindowRig {
  static ContextDesc desc() {
    ContextDesc d;
    d.validation = true;
    d.instance_extensions = Window::required_instance_extensions();
    d.swapchain = true;
    return d;
  }
  WindowRig(const char* title, uint32_t w, uint32_t h)
      : ctx(desc()), cache(ctx, ""), window(ctx, title, w, h),
        renderer(ctx, cache, {window.width(), window.height(), window.format()}) {}
  Context ctx;
  PipelineCache cache;
  Window window;
  DeferredRenderer renderer;
};

TEST(Window, DrawsResizesMinimisesAndCloses) {
  if (!display_available()) GTEST_SKIP() << "no display (run under xvfb-run)";
  WindowRig rig("halogen window test", 320, 240);
  auto& [ctx, cache, window, renderer] = rig;
  const SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  const auto scene = renderer.upload(asset);

  int drawn = 0;
  auto frame = [&] {
    window.poll();
    return window.draw([&](const ExternalTarget& target, uint32_t w, uint32_t h) {
      renderer.resize(w, h);
      renderer.render_to(render::smoke_frame(asset, float(w) / float(h)), *scene, target);
      ++drawn;
    });
  };
  for (int i = 0; i < 3; ++i) frame();
  EXPECT_EQ(drawn, 3);

  window.set_size(200, 150);
  for (int i = 0; i < 20 && (renderer.width() != 200 || drawn < 5); ++i) frame();
  EXPECT_EQ(renderer.width(), 200u);
  EXPECT_EQ(renderer.height(), 150u);

  glfwIconifyWindow(window.glfw());
  const bool minimised = wait_until_minimised(window, true);
  if (window_manager_expected()) {
    EXPECT_TRUE(minimised) << "the window manager did not minimise the window";
  }
  const int before_minimised = drawn;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(frame(), !minimised);  // a minimised window draws nothing
  EXPECT_EQ(drawn, before_minimised + (minimised ? 0 : 5));
  glfwRestoreWindow(window.glfw());
  EXPECT_TRUE(wait_until_minimised(window, false)) << "the window stayed minimised after glfwRestoreWindow";
  const int before_restored = drawn;
  for (int i = 0; i < 10 && drawn < before_restored + 5; ++i) frame();
  EXPECT_EQ(drawn, before_restored + 5) << "drawing did not resume after the restore";
  std::printf("minimising %s\n", minimised ? "took effect (a window manager runs)" : "was a no-op (no window manager)");

  window.request_close();
  EXPECT_TRUE(window.should_close());
  EXPECT_EQ(ctx.validation_counts().error.load(), 0u);
}

// A thousand frames through the pipelined path (submit_to, then the previous frame's finish) while
// the window is resized to a new size every 40 frames and asked to minimise and restore every
// 100: no validation error, every ticket redeemed, and the live Vulkan objects (swapchain images'
// views, the renderer's targets) back to their count after the first cycle (issue 25's window
// soak). With a window manager (ctest's with_window_manager.sh) each of the ten minimise and
// restore requests must take effect and the ten frames in between draw nothing; under a bare
// Xvfb iconifying does nothing (the test prints how many frames were minimised: 0 there).
TEST(Window, AThousandFramesOfResizingAndMinimisingLeakNothing) {
  if (!display_available()) GTEST_SKIP() << "no display (run under xvfb-run)";
  WindowRig rig("halogen window soak", 160, 120);
  auto& [ctx, cache, window, renderer] = rig;
  SceneAsset asset;
  MaterialAsset grey;
  add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), add_material(asset, grey));
  const auto scene = renderer.upload(asset);
  FrameTicket in_flight;
  uint32_t drawn = 0, finished = 0, minimised_frames = 0, minimised_and_drawn = 0, minimise_took = 0, restore_took = 0;
  int64_t objects_after_first_cycle = -1;
  const uint32_t sizes[4][2] = {{160, 120}, {240, 135}, {96, 96}, {200, 150}};
  for (uint32_t i = 0; i < 1000; ++i) {
    if (i % 40 == 20) window.set_size(sizes[(i / 40) % 4][0], sizes[(i / 40) % 4][1]);
    if (i % 100 == 60) glfwIconifyWindow(window.glfw());
    if (i % 100 == 70) glfwRestoreWindow(window.glfw());
    if (i % 100 == 60 || i % 100 == 70) {  // let the window manager act (a few ms; a no-op without one)
      const bool want = i % 100 == 60;
      const bool took = window_manager_expected() ? wait_until_minimised(window, want)
                                                  : (glfwWaitEventsTimeout(0.01), window.minimized() == want);
      (want ? minimise_took : restore_took) += took ? 1 : 0;
    }
    window.poll();
    const bool minimised = window.minimized();
    minimised_frames += minimised ? 1 : 0;
    const bool drew = window.draw([&](const ExternalTarget& target, uint32_t w, uint32_t h) {
      renderer.resize(w, h);
      FrameDescription f;
      f.view = frame_bounds(glm::vec3(-0.5f), glm::vec3(0.5f), glm::vec3(0.4f, 0.5f, 1.0f), 0.8f, float(w) / float(h));
      f.ambient = glm::vec3(0.6f);
      append_asset_draws(asset, glm::mat4(1.0f), f.opaque);
      const FrameTicket ticket = renderer.submit_to(f, *scene, target);
      if (in_flight.serial) {
        renderer.finish(in_flight);
        ++finished;
      }
      in_flight = ticket;
    });
    drawn += drew ? 1 : 0;
    minimised_and_drawn += minimised && drew ? 1 : 0;
    if (i == 199) {
      renderer.wait_idle();
      objects_after_first_cycle = live_vulkan_objects().total();
    }
  }
  if (in_flight.serial) {
    renderer.finish(in_flight);
    ++finished;
  }
  renderer.wait_idle();
  std::printf("%u of 1000 frames drawn, %u minimised (%u of 10 minimise and %u of 10 restore requests took effect), "
              "%lld live Vulkan objects\n",
              drawn, minimised_frames, minimise_took, restore_took, static_cast<long long>(live_vulkan_objects().total()));
  if (window_manager_expected()) {  // frames 60-69 of each hundred
    EXPECT_EQ(minimise_took, 10u);
    EXPECT_EQ(minimised_frames, 100u);
  }
  EXPECT_EQ(restore_took, 10u);
  EXPECT_GT(drawn, 800u);
  EXPECT_EQ(minimised_and_drawn, 0u);  // a minimised window draws nothing
  EXPECT_LE(drawn, 1000u - minimised_frames);
  EXPECT_EQ(finished, drawn);
  // The window was last resized to sizes[(980 / 40) % 4] at frame 980, as at frame 180: the same
  // swapchain and target sizes, so the same objects, as after the first two cycles.
  EXPECT_EQ(live_vulkan_objects().total(), objects_after_first_cycle);
  EXPECT_EQ(ctx.validation_counts().error.load(), 0u);
}

}  // namespace
}  // namespace halogen::render
