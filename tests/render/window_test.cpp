// Window mode: a real GLFW window on a display (ctest runs this binary under xvfb-run), drawn
// through the same renderer as headless mode; resizing and minimising never crash.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/window.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::render {
namespace {

TEST(Window, DrawsResizesMinimisesAndCloses) {
  if (!display_available()) GTEST_SKIP() << "no display (run under xvfb-run)";
  ContextDesc desc;
  desc.validation = true;
  desc.instance_extensions = Window::required_instance_extensions();
  desc.swapchain = true;
  Context ctx(desc);
  PipelineCache cache(ctx, "");
  Window window(ctx, "halogen window test", 320, 240);
  DeferredRenderer renderer(ctx, cache, {window.width(), window.height(), window.format()});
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

}  // namespace
}  // namespace halogen::render
