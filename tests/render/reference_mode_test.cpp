// The reference precision (RendererDesc::precision = reference): the same frame description as
// the talk's packing, rendered with RGBA16F accumulation, octahedral RG32F normals and D32
// reversed-Z depth. It must agree with the talk's image within a small FLIP (the packing is
// the only difference: measured 0.021 mean, 4/255 at most), store depth reversed with the
// weapon nearest, and keep light beyond the talk's [0..2] range. Runs under the validation
// layer like every Vulkan test.
#include <cstdio>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/render/cascades.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

MaterialAsset material(glm::vec3 colour, float roughness, float metallic = 0.0f) {
  MaterialAsset m;
  m.base_color = glm::vec4(colour, 1.0f);
  m.roughness = roughness;
  m.metallic = metallic;
  return m;
}

// A floor, crates of three materials and a weapon-sized box, under the sun (four cascades), a
// shadowed spot and four point lights.
struct Scene {
  SceneAsset asset;
  uint32_t gun = 0;
  Scene() {
    const uint32_t floor = add_material(asset, material({0.6f, 0.58f, 0.55f}, 0.9f));
    const uint32_t crate = add_material(asset, material({0.55f, 0.35f, 0.2f}, 0.7f));
    const uint32_t metal = add_material(asset, material({0.8f, 0.8f, 0.85f}, 0.3f, 1.0f));
    add_plane(asset, 40.0f, glm::mat4(1.0f), floor);
    for (int i = 0; i < 6; ++i)
      add_box(asset, glm::vec3(0.5f), glm::translate(glm::mat4(1.0f), {-3.0f + 1.3f * float(i), 0.5f, -4.0f - 1.5f * float(i % 3)}),
              i % 2 ? metal : crate);
    gun = add_box(asset, {0.05f, 0.05f, 0.25f}, glm::mat4(1.0f), metal);
    asset.instances.pop_back();  // drawn only as the weapon
  }
};

RendererDesc reference_desc() {
  RendererDesc d{kW, kH};
  d.precision = GBufferPrecision::reference;
  return d;
}

// A renderer in each precision, sharing one pipeline cache.
struct BothPrecisions {
  PipelineCache cache;
  DeferredRenderer talk, reference;
  explicit BothPrecisions(const Context& ctx)
      : cache(ctx, ""), talk(ctx, cache, {kW, kH}), reference(ctx, cache, reference_desc()) {}
};

FrameDescription make_frame(const Scene& s, const GpuScene& scene) {
  FrameDescription f;
  const glm::mat4 camera = glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.7f, 3.0f), glm::vec3(0.0f, 0.6f, -5.0f), glm::vec3(0, 1, 0)));
  f.view = make_view(camera, 1.0f, float(kW) / float(kH), 0.1f, 80.0f);
  f.ambient = glm::vec3(0.05f);
  scene.append_draws(s.asset, glm::mat4(1.0f), f.opaque);
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.5f, -0.8f, -0.3f));
  sun.intensity = 1.0f;
  sun.cast_shadows = true;
  f.suns.push_back(sun);
  f.sun_shadow = compute_sun_shadow(f.view, sun, 0, f.origin);
  for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c] = f.opaque;
  LocalLight spot;
  spot.type = LocalLightType::spot;
  spot.position = {2.0f, 3.0f, -2.0f};
  spot.direction = glm::normalize(glm::vec3(-2.0f, -3.0f, -3.0f));
  spot.radius = 10.0f;
  spot.intensity = 1.5f;
  spot.cast_shadows = true;
  ShadowList list;
  list.view_proj[0] = spot_shadow_view_proj(spot);
  list.parts = f.opaque;
  spot.shadow_list = 0;
  f.shadow_lists.push_back(list);
  f.lights.push_back(spot);
  for (int i = 0; i < 4; ++i) {
    LocalLight p;
    p.position = {-3.0f + 2.0f * float(i), 0.8f, -3.0f};
    p.radius = 2.5f;
    p.color = glm::vec3(i % 2 ? 1.0f : 0.4f, 0.7f, i % 2 ? 0.4f : 1.0f);
    p.intensity = 1.2f;
    f.lights.push_back(p);
  }
  // The weapon: held low on the right, in its own projection.
  DrawPart gun;
  gun.primitive = s.gun;
  gun.material = scene.primitives()[s.gun].material;
  gun.world = gun.prev_world = camera * glm::translate(glm::mat4(1.0f), {0.15f, -0.14f, -0.46f});
  f.weapon.push_back(gun);
  return f;
}

TEST_F(VulkanTest, ReferenceModeAgreesWithTheTalksPackingWithinASmallFlip) {
  BothPrecisions both(context());
  DeferredRenderer &talk = both.talk, &reference = both.reference;
  const Scene s;
  const auto talk_scene = talk.upload(s.asset);
  const auto ref_scene = reference.upload(s.asset);
  const FrameDescription f = make_frame(s, *talk_scene);
  // The reference's shadow map is larger (kReferenceShadowMapSize): the same here, so the
  // packing is the only difference.
  talk.settings().shadow_map_size = kReferenceShadowMapSize;
  const FrameStats ts = talk.render(f, *talk_scene);
  const FrameStats rs = reference.render(f, *ref_scene);
  EXPECT_EQ(ts.draws, rs.draws);
  EXPECT_EQ(rs.cascades, 4u);
  EXPECT_EQ(rs.shadow_maps, 1u);
  EXPECT_EQ(rs.weapon_draws, 1u);
  const HostImage a = talk.read_output(), b = reference.read_output();
  const FlipResult flip_result = flip(b, a);
  std::printf("talk packing vs reference: mean FLIP %.5f, p99 %.5f, PSNR %.2f dB, max difference %d/255\n", flip_result.mean,
              flip_result.p99, psnr(b, a), max_channel_difference(b, a));
  // Measured: mean 0.021, p99 0.067, at most 4/255. The talk's RGBA8 accumulation rounds once
  // per light (additive blends into 8 bits), so the error grows with the lights on a pixel;
  // one 8-bit step on a flat area is already 0.03 FLIP.
  EXPECT_NE(a.pixels, b.pixels) << "the precision changed nothing";
  EXPECT_LT(flip_result.mean, 0.03);
  EXPECT_LT(flip_result.p99, 0.1);
  EXPECT_LE(max_channel_difference(b, a), 6);
}

TEST_F(VulkanTest, ReferenceModeStoresReversedDepthWithTheWeaponNearest) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, reference_desc());
  const Scene s;
  const auto scene = renderer.upload(s.asset);
  const FrameDescription f = make_frame(s, *scene);
  renderer.render(f, *scene);
  const std::vector<float> depth = renderer.read_depth();
  std::size_t sky = 0, world = 0, weapon = 0;
  for (float d : depth) {
    if (d == 0.0f) ++sky;
    else if (encoding::is_weapon_depth_reference(d)) ++weapon;
    else ++world;
  }
  EXPECT_GT(sky, 0u) << "the sky above the horizon is cleared to 0 (the far plane)";
  EXPECT_GT(world, depth.size() / 4);
  EXPECT_GT(weapon, 50u);
  // The floor right under the view's centre line rebuilds to a point on the floor (y = 0).
  const std::size_t x = kW / 2, y = kH - 10;
  const float stored = depth[y * kW + x];
  ASSERT_FALSE(encoding::is_weapon_depth_reference(stored));
  const glm::vec3 p = encoding::view_position_from_depth(glm::inverse(reversed_z_projection(f.view.proj)),
                                                         {(float(x) + 0.5f) / kW, (float(y) + 0.5f) / kH},
                                                         encoding::world_depth_from_stored_reference(stored));
  const glm::vec3 world_p = glm::vec3(glm::inverse(f.view.view) * glm::vec4(p, 1.0f));
  EXPECT_NEAR(world_p.y, 0.0f, 1e-3f);
}

// Three bright lights over one white spot: their sum passes the talk's [0..2] range, where its
// RGBA8 accumulation stops (255 = 2.0); the reference keeps the sum.
TEST_F(VulkanTest, ReferenceAccumulationKeepsLightBeyondTheTalksRange) {
  BothPrecisions both(context());
  DeferredRenderer &talk = both.talk, &reference = both.reference;
  SceneAsset asset;
  add_plane(asset, 20.0f, glm::mat4(1.0f), add_material(asset, material(glm::vec3(1.0f), 1.0f)));
  const auto talk_scene = talk.upload(asset);
  const auto ref_scene = reference.upload(asset);
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 4.0f, 0.01f), glm::vec3(0.0f), glm::vec3(0, 1, 0))), 1.0f,
                     float(kW) / float(kH), 0.1f, 50.0f);
  talk_scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
  for (int i = 0; i < 3; ++i) {
    LocalLight l;
    l.position = {0.3f * float(i - 1), 0.5f, 0.0f};
    l.radius = 3.0f;
    l.intensity = 2.0f;
    f.lights.push_back(l);
  }
  talk.render(f, *talk_scene);
  reference.render(f, *ref_scene);
  const std::size_t centre = std::size_t(kH / 2) * kW + kW / 2;
  const HostImage talk_rt0 = talk.read_gbuffer(0), ref_rt0 = reference.read_gbuffer(0);
  ASSERT_EQ(ref_rt0.type, PixelType::f16);
  EXPECT_EQ(uint8_t(talk_rt0.pixels[centre * 4]), 255u) << "the talk's accumulation is not saturated here";
  uint16_t half = 0;
  std::memcpy(&half, &ref_rt0.pixels[centre * 8], sizeof half);
  const float red = glm::unpackHalf1x16(half);
  std::printf("accumulated red at the centre: reference %.3f, talk clamped at %.1f\n", red, encoding::kAccumulationRange);
  EXPECT_GT(red, 1.5f * encoding::kAccumulationRange);
}

// The reference skips nothing the talk's optimisations skip: a small distant light is
// stencil-marked, a distant shadow-casting spot (its shadow faded out by size in the talk's
// mode) renders its shadow map at full strength; a light around the camera is still drawn from
// inside (the near-plane test works on the reversed projection too).
TEST_F(VulkanTest, ReferenceModeMarksEveryLightAndShadowsEveryCaster) {
  BothPrecisions both(context());
  DeferredRenderer &talk = both.talk, &reference = both.reference;
  const Scene s;
  const auto talk_scene = talk.upload(s.asset);
  const auto ref_scene = reference.upload(s.asset);
  FrameDescription f = make_frame(s, *talk_scene);
  f.lights.resize(1);  // the shadowed spot only
  LocalLight& spot = f.lights[0];
  spot.position = {-3.0f, 1.5f, -30.0f};  // far away: small on screen
  spot.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -0.3f));
  spot.radius = 2.0f;  // 0.12 rad at 33 m: below shadow_off_size
  f.shadow_lists[0].view_proj[0] = spot_shadow_view_proj(spot);
  LocalLight tiny;
  tiny.position = {2.0f, 0.3f, -25.0f};
  tiny.radius = 0.4f;
  f.lights.push_back(tiny);
  LocalLight around;  // the camera is inside it
  around.position = {0.0f, 1.7f, 3.0f};
  around.radius = 3.0f;
  around.intensity = 0.5f;
  f.lights.push_back(around);
  const FrameStats t = talk.render(f, *talk_scene);
  const FrameStats r = reference.render(f, *ref_scene);
  ASSERT_EQ(t.lights.size(), 3u);
  ASSERT_EQ(r.lights.size(), 3u);
  EXPECT_EQ(t.shadow_maps, 0u) << "the far spot's shadow should have faded out in the talk's mode";
  EXPECT_EQ(r.shadow_maps, 1u);
  EXPECT_FALSE(t.lights[1].marked) << "the tiny light should skip marking in the talk's mode";
  EXPECT_TRUE(r.lights[1].marked);
  EXPECT_TRUE(t.lights[2].camera_inside);
  EXPECT_TRUE(r.lights[2].camera_inside);
  EXPECT_GT(r.lights[2].lit_pixels, 1000u);
}

}  // namespace
}  // namespace halogen::render
