// Window mode: a real GLFW window on a display (ctest runs this binary under xvfb-run), drawn
// through the same renderer as headless mode; resizing and minimising never crash.
#include <cstdio>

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
  for (int i = 0; i < 5; ++i) frame();  // whatever the window manager does, no crash
  glfwRestoreWindow(window.glfw());
  for (int i = 0; i < 5; ++i) frame();

  window.request_close();
  EXPECT_TRUE(window.should_close());
  EXPECT_EQ(ctx.validation_counts().error.load(), 0u);
}

// A thousand frames through the pipelined path (submit_to, then the previous frame's finish) while
// the window is resized to a new size every 40 frames and asked to minimise and restore every
// 100: no validation error, every ticket redeemed, and the live Vulkan objects (swapchain images'
// views, the renderer's targets) back to their count after the first cycle (issue 25's window
// soak). Under a bare Xvfb there is no window manager and iconifying does nothing (the test
// prints how many frames were minimised: 0 there); with one, minimised frames draw nothing.
TEST(Window, AThousandFramesOfResizingAndMinimisingLeakNothing) {
  if (!display_available()) GTEST_SKIP() << "no display (run under xvfb-run)";
  WindowRig rig("halogen window soak", 160, 120);
  auto& [ctx, cache, window, renderer] = rig;
  SceneAsset asset;
  MaterialAsset grey;
  add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), add_material(asset, grey));
  const auto scene = renderer.upload(asset);
  FrameTicket in_flight;
  uint32_t drawn = 0, finished = 0, minimised_frames = 0;
  int64_t objects_after_first_cycle = -1;
  const uint32_t sizes[4][2] = {{160, 120}, {240, 135}, {96, 96}, {200, 150}};
  for (uint32_t i = 0; i < 1000; ++i) {
    if (i % 40 == 20) window.set_size(sizes[(i / 40) % 4][0], sizes[(i / 40) % 4][1]);
    if (i % 100 == 60) glfwIconifyWindow(window.glfw());
    if (i % 100 == 70) glfwRestoreWindow(window.glfw());
    if (i % 100 == 60 || i % 100 == 70)  // let the window manager act (a few ms; none without one)
      for (int k = 0; k < 10 && window.minimized() != (i % 100 == 60); ++k) glfwWaitEventsTimeout(0.01);
    minimised_frames += window.minimized() ? 1 : 0;
    window.poll();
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
  std::printf("%u of 1000 frames drawn, %u minimised, %lld live Vulkan objects\n", drawn, minimised_frames,
              static_cast<long long>(live_vulkan_objects().total()));
  EXPECT_GT(drawn, 800u);
  EXPECT_LE(drawn, 1000u - minimised_frames);  // a minimised window draws nothing
  EXPECT_EQ(finished, drawn);
  // The window was last resized to sizes[(980 / 40) % 4] at frame 980, as at frame 180: the same
  // swapchain and target sizes, so the same objects, as after the first two cycles.
  EXPECT_EQ(live_vulkan_objects().total(), objects_after_first_cycle);
  EXPECT_EQ(ctx.validation_counts().error.load(), 0u);
}

}  // namespace
}  // namespace halogen::render
