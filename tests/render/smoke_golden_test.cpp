// The first golden: FlightHelmet lit by one directional light, through the whole deferred
// frame (geometry pass, sun, output), compared with tests/golden/flighthelmet_sun.png.
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

TEST_F(VulkanTest, FlightHelmetLitBySunMatchesGolden) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {640, 360});
  const SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  EXPECT_TRUE(asset.warnings.empty()) << asset.warnings.front();
  const auto scene = renderer.upload(asset);
  const FrameDescription frame = render::smoke_frame(asset, 640.0f / 360.0f);
  const FrameStats stats = renderer.render(frame, *scene);
  // Five opaque parts into the G-buffer; the lenses (LensesMat, alphaMode BLEND) in the forward
  // transparent pass.
  EXPECT_EQ(stats.draws, 5u);
  EXPECT_EQ(stats.transparent_draws, 1u);
  EXPECT_GT(stats.triangles, 90000u);
  const testing::CompareReport r = testing::check_golden("flighthelmet_sun", renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(VulkanTest, EmptyFrameShowsOnlyTheBackground) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {64, 32});
  const SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  const auto scene = renderer.upload(asset);
  FrameDescription frame;
  frame.background = glm::vec3(0.5f, 0.25f, 0.0f);
  const FrameStats stats = renderer.render(frame, *scene);
  EXPECT_EQ(stats.draws, 0u);
  const HostImage out = renderer.read_output();
  // 0.5 linear -> sRGB 188, 0.25 -> 137 (one 8-bit step of rounding allowed).
  for (std::size_t p = 0; p < std::size_t(out.width) * out.height; ++p) {
    ASSERT_NEAR(int(out.pixels[p * 4 + 0]), 188, 1);
    ASSERT_NEAR(int(out.pixels[p * 4 + 1]), 137, 1);
    ASSERT_EQ(int(out.pixels[p * 4 + 2]), 0);
  }
  // Nothing to draw: the geometry pass is only its clear (no draw), the output pass shows the
  // background; every other pass, shadow map and cascade is skipped. (Its cost against the
  // clear-only floor is a benchmark figure: docs/BENCHMARKS.md.)
  for (const PassStats& p : stats.passes)
    EXPECT_EQ(p.recorded, std::string(p.name) == "geometry" || std::string(p.name) == "output") << p.name;
  EXPECT_EQ(stats.shadow_maps, 0u);
  EXPECT_EQ(stats.cascades, 0u);
  EXPECT_EQ(stats.pixels_shaded, 0u);
}

}  // namespace
}  // namespace halogen::render
