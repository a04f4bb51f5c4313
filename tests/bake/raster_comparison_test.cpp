// Ground truth against the Vulkan renderer on a scene where the two must agree up to the
// G-buffer's packing and the rasteriser's sampling: no shadows anywhere (the ground truth
// traces no shadow rays, the renderer renders no shadow maps), every light kind, a textured
// box, a metallic one, the sky. The FLIP bound says how close "the same light model" is.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/bake/ground_truth.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_compare.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/vulkan_test.h"
#include "test_scenes.h"

namespace halogen::bake {
namespace {

using testing::add_uv_sphere;
using testing::look_at;
using testing::matte;

class GroundTruthAgainstRaster : public halogen::testing::VulkanTest {};

// A smooth 16 x 16 sRGB colour texture: low frequencies, so the rasteriser's mip chain and the
// tracer's full-resolution level give the same colours.
render::TextureAsset smooth_texture() {
  render::TextureAsset t;
  t.name = "smooth";
  t.srgb = true;
  t.image.width = t.image.height = 16;
  for (uint32_t y = 0; y < 16; ++y)
    for (uint32_t x = 0; x < 16; ++x) {
      const float a = 6.2831853f * float(x) / 16.0f, b = 6.2831853f * float(y) / 16.0f;
      for (float v : {0.6f + 0.25f * std::sin(a), 0.55f + 0.2f * std::cos(b), 0.5f + 0.2f * std::sin(a + b), 1.0f})
        t.image.pixels.push_back(std::byte(uint8_t(std::lround(v * 255.0f))));
    }
  return t;
}

TEST_F(GroundTruthAgainstRaster, AnUnshadowedSceneMatchesTheRasterisedFrameWithinAFlipBound) {
  constexpr uint32_t kW = 256, kH = 144;
  render::SceneAsset asset;
  asset.textures.push_back(smooth_texture());
  render::add_plane(asset, 40.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.55f), 0.8f)));
  render::MaterialAsset box = matte({0.9f, 0.7f, 0.5f}, 0.35f, 0.7f);
  box.base_color_texture = 0;  // near the camera: no texel is minified, so mips play no part
  render::add_box(asset, {0.6f, 0.6f, 0.6f}, glm::translate(glm::mat4(1.0f), {-1.2f, 0.6f, -0.5f}),
                  render::add_material(asset, box));
  add_uv_sphere(asset, 0.7f, {1.1f, 0.7f, 0.2f}, render::add_material(asset, matte({0.3f, 0.5f, 0.8f}, 0.5f)), 48, 24);

  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {kW, kH});
  const auto gpu = renderer.upload(asset);
  render::FrameDescription frame;
  frame.view = look_at({0.0f, 2.2f, 4.5f}, {0.0f, 0.4f, 0.0f}, float(kW) / float(kH));
  gpu->append_draws(asset, glm::mat4(1.0f), frame.opaque);
  frame.ambient = glm::vec3(0.04f);
  frame.sky.enabled = true;
  render::LocalLight point;
  point.position = {0.2f, 1.8f, 1.2f};
  point.radius = 5.0f;
  point.color = {1.0f, 0.85f, 0.7f};
  point.intensity = 1.2f;
  render::LocalLight spot;
  spot.type = render::LocalLightType::spot;
  spot.position = {-2.0f, 3.0f, 1.5f};
  spot.direction = glm::normalize(glm::vec3(0.5f, -1.0f, -0.5f));
  spot.radius = 7.0f;
  spot.color = {0.5f, 0.7f, 1.0f};
  spot.intensity = 1.5f;
  frame.lights = {point, spot};
  render::DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.6f));
  sun.intensity = 0.5f;
  frame.suns.push_back(sun);
  renderer.render(frame, *gpu);
  const render::HostImage raster = renderer.read_output();

  const TraceScene scene = TraceScene::of_frame(asset, frame);
  jobs::JobScheduler jobs;
  GroundTruthSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.visibility = Visibility::none;
  const GroundTruth gt = render_ground_truth(jobs, scene, frame, settings);
  ASSERT_TRUE(gt.complete);
  const render::HostImage traced = gt.display_image();
  const render::FlipResult f = render::flip(traced, raster);
  const double psnr = render::psnr(traced, raster);
  std::printf("ground truth against the rasterised frame: FLIP mean %.4f p99 %.4f, PSNR %.2f dB, max diff %d\n", f.mean,
              f.p99, psnr, render::max_channel_difference(traced, raster));
  // Kept for a person to look at when the bound fails.
  const std::string out = std::string(HALOGEN_TEST_OUTPUT_DIR) + "/bake/unshadowed_";
  render::write_image(traced, out + "traced.png");
  render::write_image(raster, out + "raster.png");
  render::write_image(render::flip_heat_map(f), out + "flip.png");
  // Measured: FLIP mean 0.016, PSNR 51 dB, max 12 steps, from RT0's 8-bit sRGB light / 2 (the
  // banding in the FLIP map) and the packed spec power. A light model that differs in one term
  // (a missing ambient, another attenuation, sRGB twice) lands far beyond these.
  EXPECT_LT(f.mean, 0.025);
  EXPECT_GT(psnr, 45.0);
  EXPECT_LE(render::max_channel_difference(traced, raster), 20);
}

}  // namespace
}  // namespace halogen::bake
