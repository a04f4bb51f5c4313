// The lighting methods (RendererSettings::lighting) render the same frame description to
// the same image within a small FLIP, in both precisions: the talk's stencil volumes, a
// full-screen pass per light, tiled compute, forward single-pass, forward multi-pass and the
// adaptive split of volumes and tiles. The
// scene is the light grid of the comparison benchmark (bench/render/light_scaling_bench) with
// a spot light and the weapon view-model added, at a small size. Each method records its own
// passes and nothing else, and the methods without local shadow maps say which lights they
// shaded unshadowed. Runs under the validation layer like every Vulkan test.
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/bindings.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 192, kH = 108;
constexpr LightingMethod kMethods[] = {LightingMethod::stencil_volumes, LightingMethod::full_screen,
                                       LightingMethod::tiled, LightingMethod::forward_single_pass,
                                       LightingMethod::forward_multi_pass, LightingMethod::adaptive};

struct Scene {
  LightGrid grid = make_light_grid(64, float(kW) / float(kH));
  uint32_t gun = 0;
  Scene() {
    MaterialAsset metal;
    metal.base_color = glm::vec4(0.8f, 0.8f, 0.85f, 1.0f);
    metal.roughness = 0.35f;
    metal.metallic = 1.0f;
    gun = add_box(grid.asset, {0.05f, 0.05f, 0.25f}, glm::mat4(1.0f), add_material(grid.asset, metal));
    grid.asset.instances.pop_back();  // drawn only as the weapon
  }

  FrameDescription frame(const GpuScene& scene) const {
    FrameDescription f;
    f.view = grid.view;
    f.ambient = glm::vec3(0.02f);
    scene.append_draws(grid.asset, glm::mat4(1.0f), f.opaque);
    f.lights = grid.lights;
    LocalLight spot;
    spot.type = LocalLightType::spot;
    spot.position = {-4.0f, 4.0f, 2.0f};
    spot.direction = glm::normalize(glm::vec3(1.0f, -2.0f, -1.0f));
    spot.radius = 9.0f;
    spot.intensity = 1.2f;
    f.lights.push_back(spot);
    // A light at the eye reaches the weapon (the talk's method shades it a second time there).
    LocalLight lamp;
    lamp.position = glm::vec3(glm::inverse(f.view.view) * glm::vec4(0.3f, 0.0f, 0.2f, 1.0f));
    lamp.radius = 3.0f;
    lamp.intensity = 1.5f;
    f.lights.push_back(lamp);
    DrawPart gun_part;
    gun_part.primitive = gun;
    gun_part.material = scene.primitives()[gun].material;
    gun_part.world = gun_part.prev_world = glm::inverse(f.view.view) * glm::translate(glm::mat4(1.0f), {0.15f, -0.14f, -0.46f});
    f.weapon.push_back(gun_part);
    return f;
  }
};

void expect_same_image_from_every_method(const Context& ctx, GBufferPrecision precision, double mean_bound,
                                         double p99_bound) {
  PipelineCache cache(ctx, "");
  RendererDesc desc{kW, kH};
  desc.precision = precision;
  DeferredRenderer renderer(ctx, cache, desc);
  const Scene s;
  const auto scene = renderer.upload(s.grid.asset);
  const FrameDescription f = s.frame(*scene);
  renderer.settings().lighting = LightingMethod::stencil_volumes;
  renderer.render(f, *scene);
  const HostImage talk = renderer.read_output();
  for (LightingMethod m : kMethods) {
    renderer.settings().lighting = m;
    const FrameStats stats = renderer.render(f, *scene);
    const HostImage image = renderer.read_output();
    const FlipResult e = flip(talk, image);
    std::printf("%-20s vs stencil_volumes: mean FLIP %.5f, p99 %.5f, max difference %d/255\n", lighting_method_name(m),
                e.mean, e.p99, max_channel_difference(talk, image));
    EXPECT_LT(e.mean, mean_bound) << lighting_method_name(m);
    EXPECT_LT(e.p99, p99_bound) << lighting_method_name(m);
    if (m == LightingMethod::full_screen) {  // the same light passes, only without volumes
      EXPECT_EQ(max_channel_difference(talk, image), 0);
    }
    // Only the method's own light passes ran.
    for (const char* pass : {"light_query", "tiled_lights", "forward_lights"}) ASSERT_NE(stats.pass(pass), nullptr) << pass;
    EXPECT_EQ(stats.pass("light_query")->recorded, m == LightingMethod::stencil_volumes) << lighting_method_name(m);
    // adaptive: 66 lights, none shadowed: every one tiled.
    const bool tiled = m == LightingMethod::tiled || m == LightingMethod::adaptive;
    EXPECT_EQ(stats.pass("tiled_lights")->recorded, tiled) << lighting_method_name(m);
    EXPECT_EQ(stats.lights_tiled, tiled ? f.lights.size() : 0u) << lighting_method_name(m);
    EXPECT_EQ(stats.pass("forward_lights")->recorded, m == LightingMethod::forward_multi_pass) << lighting_method_name(m);
    EXPECT_EQ(stats.weapon_lights, m == LightingMethod::stencil_volumes ? 1u : 0u) << lighting_method_name(m);
    if (tiled) {
      EXPECT_EQ(stats.tiles, ((kW + 15) / 16) * ((kH + 15) / 16));
    }
    if (m == LightingMethod::forward_single_pass || m == LightingMethod::forward_multi_pass) {
      // Each light reaches a few of the 64 floor tiles and 32 pillars, never all of them.
      EXPECT_GT(stats.forward_light_pairs, f.lights.size());
      EXPECT_LT(stats.forward_light_pairs, f.lights.size() * (f.opaque.size() + 1) / 4);
    }
  }
}

// Measured (192x108), against the stencil volumes: full-screen passes identical; tiled and
// forward mean FLIP 0.0016-0.0019, p99 0.015-0.017, at most 2/255 in the talk's precision (its
// RGBA8 target rounds after every light in the light passes and forward multi-pass, once in
// tiled and forward single-pass); in the reference precision tiled 0.00001 and the forward
// methods 0.0016 (they shade the material unquantised, not read back from the G-buffer).
TEST_F(VulkanTest, EveryLightingMethodRendersTheSameImageInTheTalksPrecision) {
  expect_same_image_from_every_method(context(), GBufferPrecision::talk, 0.006, 0.05);
}

TEST_F(VulkanTest, EveryLightingMethodRendersTheSameImageInTheReferencePrecision) {
  expect_same_image_from_every_method(context(), GBufferPrecision::reference, 0.006, 0.05);
}

// Past one uniform-buffer window of lights (HALOGEN_LIGHT_WINDOW, 128) the tiled method culls
// and shades window by window, each adding its sum into RT0: 400 lights (four windows) give the
// stencil volumes' image in the reference precision, within the rounding of the RGBA16F
// target's four adds against the volumes' 400 (measured: mean FLIP 0.00115, at most 1/255; a
// window left out would darken the floor by a quarter).
TEST_F(VulkanTest, TiledLightingPastOneWindowOfLightsRendersTheVolumesImage) {
  PipelineCache cache(context(), "");
  RendererDesc desc{kW, kH};
  desc.precision = GBufferPrecision::reference;
  DeferredRenderer renderer(context(), cache, desc);
  const LightGrid grid = make_light_grid(400, float(kW) / float(kH));
  const auto scene = renderer.upload(grid.asset);
  FrameDescription f;
  f.view = grid.view;
  f.ambient = glm::vec3(0.02f);
  scene->append_draws(grid.asset, glm::mat4(1.0f), f.opaque);
  f.lights = grid.lights;
  ASSERT_GT(f.lights.size(), 3u * HALOGEN_LIGHT_WINDOW);
  renderer.settings().lighting = LightingMethod::stencil_volumes;
  renderer.render(f, *scene);
  const HostImage volumes = renderer.read_output();
  renderer.settings().lighting = LightingMethod::tiled;
  const FrameStats stats = renderer.render(f, *scene);
  const HostImage tiled = renderer.read_output();
  EXPECT_EQ(stats.lights_tiled, f.lights.size());
  const FlipResult e = flip(volumes, tiled);
  std::printf("%zu lights tiled in %zu windows vs stencil volumes: mean FLIP %.5f, p99 %.5f, max difference %d/255\n",
              f.lights.size(), (f.lights.size() + HALOGEN_LIGHT_WINDOW - 1) / HALOGEN_LIGHT_WINDOW, e.mean, e.p99,
              max_channel_difference(volumes, tiled));
  EXPECT_LT(e.mean, 0.003);
  EXPECT_LT(max_channel_difference(volumes, tiled), 3);
  // Lit at all: the window bookkeeping could drop lights and still match a dark image.
  double sum = 0.0;
  for (std::byte v : tiled.pixels) sum += double(std::to_integer<int>(v));
  EXPECT_GT(sum / double(tiled.pixels.size()), 20.0);
}

// Makes the frame's spot light (Scene::frame) cast a shadow of the whole scene, at full strength;
// returns its index.
std::size_t shadow_the_spot(FrameDescription& f) {
  const std::size_t index = f.lights.size() - 2;
  LocalLight& spot = f.lights[index];
  spot.cast_shadows = true;
  spot.shadow_list = 0;
  spot.shadow_strength = 1.0f;  // not faded by its size on screen
  ShadowList list;
  list.view_proj[0] = spot_shadow_view_proj(spot);
  list.parts = f.opaque;
  f.shadow_lists.push_back(list);
  return index;
}

// The methods without local shadow maps shade a shadowed light unshadowed, and say so.
TEST_F(VulkanTest, TiledAndForwardMethodsCountTheShadowsTheyDoNotRender) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const Scene s;
  const auto scene = renderer.upload(s.grid.asset);
  FrameDescription f = s.frame(*scene);
  shadow_the_spot(f);
  for (LightingMethod m : kMethods) {
    renderer.settings().lighting = m;
    const FrameStats stats = renderer.render(f, *scene);
    const bool light_passes = m == LightingMethod::stencil_volumes || m == LightingMethod::full_screen ||
                              m == LightingMethod::adaptive;  // its shadowed lights go through volumes
    EXPECT_EQ(stats.shadow_maps, light_passes ? 1u : 0u) << lighting_method_name(m);
    EXPECT_EQ(stats.lights_unshadowed, light_passes ? 0u : 1u) << lighting_method_name(m);
  }
}

// The adaptive method: a few lights through the stencil volumes alone, the same image; many,
// the shadowed one through a volume with its shadow map (run on the device) and the rest tiled,
// the image within the methods' FLIP of the stencil volumes'.
TEST_F(VulkanTest, AdaptiveLightingTakesVolumesForAFewLightsAndTilesTheRestKeepingShadows) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const Scene s;
  const auto scene = renderer.upload(s.grid.asset);
  FrameDescription f = s.frame(*scene);
  auto render_with = [&](LightingMethod m, FrameStats* stats = nullptr) {
    renderer.settings().lighting = m;
    const FrameStats st = renderer.render(f, *scene);
    if (stats) *stats = st;
    return renderer.read_output();
  };
  // A few lights: at most adaptive_tiled_above.
  const FrameDescription many = f;
  f.lights.assign(many.lights.end() - 3, many.lights.end());
  ASSERT_LE(f.lights.size(), renderer.settings().adaptive_tiled_above);
  FrameStats few;
  const HostImage volumes_few = render_with(LightingMethod::stencil_volumes);
  EXPECT_EQ(max_channel_difference(volumes_few, render_with(LightingMethod::adaptive, &few)), 0);
  EXPECT_EQ(few.lights_tiled, 0u);
  EXPECT_TRUE(few.pass("light_query")->recorded);
  EXPECT_FALSE(few.pass("tiled_lights")->recorded);
  // Many lights, the spot shadowed by the whole scene.
  f = many;
  const std::size_t spot_index = shadow_the_spot(f);
  FrameStats split;
  const HostImage volumes = render_with(LightingMethod::stencil_volumes);
  const HostImage adaptive = render_with(LightingMethod::adaptive, &split);
  EXPECT_EQ(split.lights_tiled, f.lights.size() - 1);
  EXPECT_EQ(split.shadow_maps, 1u);
  EXPECT_EQ(split.lights_unshadowed, 0u);
  EXPECT_TRUE(split.pass("light_query")->recorded);
  EXPECT_TRUE(split.pass("tiled_lights")->recorded);
  ASSERT_EQ(split.lights.size(), f.lights.size());
  for (std::size_t i = 0; i < f.lights.size(); ++i) {
    EXPECT_EQ(split.lights[i].queried, i == spot_index) << "light " << i;
    EXPECT_EQ(split.lights[i].tiled, i != spot_index) << "light " << i;
  }
  EXPECT_TRUE(split.lights[spot_index].shadowed);
  const FlipResult to_volumes = flip(volumes, adaptive);
  EXPECT_LT(to_volumes.mean, 0.006);
  // Its shadow map ran on the device (where it counts shader invocations).
  if (split.observed) {
    EXPECT_GT(split.lights[spot_index].shadow_vertices, 0u);
  }
}

// A frame without lights or without geometry dispatches nothing.
TEST_F(VulkanTest, TiledLightingSkipsFramesWithNothingToShade) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  renderer.settings().lighting = LightingMethod::tiled;
  const Scene s;
  const auto scene = renderer.upload(s.grid.asset);
  FrameDescription f = s.frame(*scene);
  f.lights.clear();
  FrameStats stats = renderer.render(f, *scene);
  EXPECT_FALSE(stats.pass("tiled_lights")->recorded);
  EXPECT_EQ(stats.tiles, 0u);
  f = s.frame(*scene);
  f.opaque.clear();
  f.weapon.clear();
  stats = renderer.render(f, *scene);
  EXPECT_FALSE(stats.pass("tiled_lights")->recorded);
}

}  // namespace
}  // namespace halogen::render
