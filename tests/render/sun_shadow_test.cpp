// The sun's cascaded shadows on the GPU: shadows appear where the geometry says, shadow =
// min(real-time, sun occlusion), the shimmer metric (stabilised cascade maps are bit-identical
// under sub-texel camera motion, the naive fit is not), the sky, the statistics, and the
// 4-cascade golden.
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/cascades.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/vk_check.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 480, kH = 270;

// A floor and a field of crates and pillars running 60 m away from the camera.
struct BoxField {
  SceneAsset asset;
  explicit BoxField(float floor_sun_occlusion = 1.0f) {
    MaterialAsset floor_m;
    floor_m.base_color = glm::vec4(0.65f, 0.63f, 0.58f, 1.0f);
    floor_m.metallic = 0.0f;
    floor_m.roughness = 0.9f;
    floor_m.sun_occlusion = floor_sun_occlusion;
    MaterialAsset crate_m = floor_m;
    crate_m.base_color = glm::vec4(0.55f, 0.35f, 0.2f, 1.0f);
    crate_m.sun_occlusion = 1.0f;
    const uint32_t floor = add_material(asset, floor_m);
    const uint32_t crate = add_material(asset, crate_m);
    add_plane(asset, 160.0f, glm::mat4(1.0f), floor);
    for (int row = 0; row < 8; ++row)
      for (int col = -3; col <= 3; ++col) {
        const float z = -2.0f - 8.0f * float(row), x = 4.0f * float(col) + (row % 2 ? 2.0f : 0.0f);
        const float h = 0.5f + 0.25f * float((row + col + 8) % 3);
        add_box(asset, glm::vec3(0.5f, h, 0.5f), glm::translate(glm::mat4(1.0f), {x, h, z}), crate);
      }
    add_box(asset, glm::vec3(0.3f, 4.0f, 0.3f), glm::translate(glm::mat4(1.0f), {3.0f, 4.0f, -4.0f}), crate);
  }
};

DirectionalLight field_sun(uint32_t cascades = 4, bool stabilize = true) {
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.55f, -0.7f, -0.45f));
  sun.color = glm::vec3(1.0f, 0.95f, 0.85f);
  sun.intensity = 1.4f;
  sun.cast_shadows = true;
  sun.cascades.count = cascades;
  sun.cascades.shadow_distance = 70.0f;
  sun.cascades.stabilize = stabilize;
  return sun;
}

View field_view(glm::vec3 eye, float yaw, float pitch) {
  glm::mat4 world = glm::translate(glm::mat4(1.0f), eye);
  world = glm::rotate(world, yaw, glm::vec3(0, 1, 0));
  world = glm::rotate(world, pitch, glm::vec3(1, 0, 0));
  return make_view(world, 0.9f, float(kW) / float(kH), 0.1f, 120.0f);
}

// The frame with the sun's cascades; every opaque part casts into every cascade (the
// extraction's culling is tested in gameplay/).
FrameDescription field_frame(const SceneAsset& asset, const GpuScene& scene, const View& view,
                             const DirectionalLight& sun) {
  FrameDescription f;
  f.view = view;
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.04f);
  f.suns.push_back(sun);
  if (sun.cast_shadows) {
    f.sun_shadow = compute_sun_shadow(view, sun, 0, glm::dvec3(0.0));
    for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c] = f.opaque;
  }
  return f;
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

// Byte offset of the RGBA8 pixel showing `world`, or -1 when it is off screen or hidden behind
// other geometry (its depth is not the depth buffer's there).
long visible_pixel(const View& view, glm::vec3 world, const std::vector<float>& depth) {
  const glm::vec4 c = view.proj * view.view * glm::vec4(world, 1.0f);
  const glm::vec3 ndc = glm::vec3(c) / c.w;
  if (c.w <= 0.0f || std::abs(ndc.x) >= 1.0f || std::abs(ndc.y) >= 1.0f) return -1;
  const int x = int((ndc.x * 0.5f + 0.5f) * kW), y = int((ndc.y * 0.5f + 0.5f) * kH);
  const std::size_t i = std::size_t(y) * kW + x;
  if (std::abs(encoding::world_depth_from_stored(depth[i]) - ndc.z) > 2e-4f) return -1;
  return long(i * 4);
}

// Where the sun's ray through `caster` meets the floor (y = 0).
glm::vec3 floor_shadow_of(glm::vec3 caster, const DirectionalLight& sun) {
  return caster + sun.direction * (caster.y / -sun.direction.y);
}

const View kFieldView = field_view({0.0f, 3.0f, 6.0f}, 0.0f, -0.2f);

TEST_F(VulkanTest, SunOverABoxFieldWithFourCascadesMatchesGoldens) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun());
  f.sky.enabled = true;
  const FrameStats stats = renderer.render(f, *scene);
  EXPECT_EQ(stats.cascades, 4u);
  EXPECT_EQ(stats.cascade_draws, 4u * f.opaque.size());
  bool ran = false;
  for (const PassStats& p : stats.passes)
    if (std::string(p.name) == "sun_shadow") ran = p.recorded && p.gpu_ms > 0.0;
  EXPECT_TRUE(ran) << "the sun_shadow pass did not run or has no GPU time";
  const auto image = testing::check_golden("sun_box_field_4_cascades", renderer.read_output());
  EXPECT_TRUE(image.passed) << image.message;
  // The debug view tints each pixel by the cascade it reads: all four appear, near to far.
  renderer.settings().view = GBufferView::cascades;
  renderer.render(f, *scene);
  const HostImage tinted = renderer.read_output();
  const auto debug = testing::check_golden("sun_box_field_cascade_view", tinted);
  EXPECT_TRUE(debug.passed) << debug.message;
}

TEST_F(VulkanTest, SunShadowFallsWhereTheRaysSayAndNowhereElse) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  const DirectionalLight sun = field_sun();
  const FrameDescription shadowed_frame = field_frame(field.asset, *scene, kFieldView, sun);
  DirectionalLight no_shadow = sun;
  no_shadow.cast_shadows = false;
  const FrameDescription lit_frame = field_frame(field.asset, *scene, kFieldView, no_shadow);
  renderer.render(shadowed_frame, *scene);
  const HostImage shadowed = renderer.read_output();
  const FrameStats lit_stats = renderer.render(lit_frame, *scene);
  EXPECT_EQ(lit_stats.cascades, 0u);
  const HostImage lit = renderer.read_output();
  const std::vector<float> depth = renderer.read_depth();
  // The pillar (top at y = 8, at x = 3, z = -4) throws a long shadow; the visible points along
  // it on the floor are dark, across cascades.
  int checked = 0;
  for (float t = 0.1f; t < 1.0f; t += 0.1f) {
    const glm::vec3 p = floor_shadow_of({3.0f, 8.0f * t, -4.0f}, sun);
    const long px = visible_pixel(kFieldView, p, depth);
    if (px < 0) continue;
    EXPECT_LT(int(shadowed.pixels[px]) + 25, int(lit.pixels[px])) << "floor at " << p.x << ", " << p.z << " is lit";
    ++checked;
  }
  EXPECT_GE(checked, 4);
  // Open floor in front of the field is sunlit in both: no acne.
  int acne = 0, floor_checked = 0;
  for (float x = -3.0f; x <= 3.0f; x += 0.25f)
    for (float z = -1.0f; z <= 1.5f; z += 0.25f) {
      const long px = visible_pixel(kFieldView, {x, 0.0f, z}, depth);
      if (px < 0) continue;
      ++floor_checked;
      if (std::abs(int(shadowed.pixels[px]) - int(lit.pixels[px])) > 2) ++acne;
    }
  EXPECT_GT(floor_checked, 100);
  EXPECT_EQ(acne, 0) << "sunlit floor darkened by the cascades (acne)";
}

// Shadow = min(real-time shadow, sun occlusion): a floor with sun occlusion 0.5 gets half the
// sun where it is lit, and no sun where a caster shadows it (not 0.5 x something).
TEST_F(VulkanTest, SunLightIsTheMinimumOfCascadeShadowAndSunOcclusion) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const DirectionalLight sun = field_sun();
  struct Frame {
    HostImage image;
    std::vector<float> depth;
  };
  auto render_field = [&](float occlusion, bool shadows) {
    const BoxField field(occlusion);
    const auto scene = renderer.upload(field.asset);
    DirectionalLight s = sun;
    s.cast_shadows = shadows;
    FrameDescription f = field_frame(field.asset, *scene, kFieldView, s);
    f.ambient = glm::vec3(0.0f);
    renderer.render(f, *scene);
    return Frame{renderer.read_output(), renderer.read_depth()};
  };
  const Frame full = render_field(1.0f, true);
  const Frame half = render_field(0.5f, true);
  const Frame half_no_rt = render_field(0.5f, false);
  // A visible floor point in the pillar's shadow, and one in the open.
  const long open_px = visible_pixel(kFieldView, {-1.0f, 0.0f, 0.5f}, full.depth);
  long shadow_px = -1;
  for (float t = 0.2f; t < 1.0f && shadow_px < 0; t += 0.1f)
    shadow_px = visible_pixel(kFieldView, floor_shadow_of({3.0f, 8.0f * t, -4.0f}, sun), full.depth);
  ASSERT_GE(open_px, 0);
  ASSERT_GE(shadow_px, 0);
  auto linear = [](const Frame& f, long px) { return srgb_to_linear(float(f.image.pixels[px]) / 255.0f); };
  const float full_open = linear(full, open_px), full_shadow = linear(full, shadow_px);
  const float half_open = linear(half, open_px), half_shadow = linear(half, shadow_px);
  const float half_open_no_rt = linear(half_no_rt, open_px), half_shadow_no_rt = linear(half_no_rt, shadow_px);
  EXPECT_GT(full_open, 0.2f);
  EXPECT_NEAR(half_open, 0.5f * full_open, 0.02f) << "sun occlusion 0.5 not honoured on lit floor";
  EXPECT_LT(full_shadow, 0.01f) << "the pillar's real-time shadow is missing";
  EXPECT_LT(half_shadow, 0.01f) << "min(shadow 0, occlusion 0.5) must be 0";
  EXPECT_NEAR(half_shadow_no_rt, 0.5f * full_open, 0.02f) << "without cascades only the occlusion applies";
  EXPECT_NEAR(half_open_no_rt, half_open, 0.01f);
}

// The shimmer metric: 60 frames of sub-texel camera translation and rotation over static
// geometry. Stabilised: each cascade's map is bit-identical to the previous frame's unless the
// cascade itself moved by a whole texel (its matrix changed), which happens at most twice.
// The naive fit (the toggle off): the maps change on (nearly) every frame.
struct ShimmerResult {
  int unchanged_matrix_but_content_differs = 0;
  int matrix_changes = 0;
  int content_changes = 0;
  int pairs = 0;
};

ShimmerResult run_shimmer(DeferredRenderer& renderer, const BoxField& field, const GpuScene& scene, bool stabilize) {
  const DirectionalLight sun = field_sun(4, stabilize);
  ShimmerResult r;
  std::vector<uint16_t> previous;
  SunShadow previous_cascades;
  for (int i = 0; i < 60; ++i) {
    // 0.25 mm and 4.5 microradians per frame: 15 mm and 0.27 mrad in all, under a texel of
    // the finest cascade (about 1.8 cm here).
    const View v = field_view({0.0002f * i, 3.0f, 6.0f - 0.00015f * i}, 4e-6f * i, -0.2f + 2e-6f * i);
    const FrameDescription f = field_frame(field.asset, scene, v, sun);
    renderer.render(f, scene);
    std::vector<uint16_t> map = renderer.read_cascade_map();
    if (i > 0) {
      for (uint32_t c = 0; c < 4; ++c) {
        const bool same_matrix =
            std::memcmp(&f.sun_shadow.view_proj[c], &previous_cascades.view_proj[c], sizeof(glm::mat4)) == 0;
        bool same_content = true;
        const uint32_t x0 = (c % 2) * kCascadeSize, y0 = (c / 2) * kCascadeSize;
        for (uint32_t y = y0; y < y0 + kCascadeSize && same_content; ++y)
          same_content = std::memcmp(&map[y * 1024 + x0], &previous[y * 1024 + x0], kCascadeSize * 2) == 0;
        r.pairs += 1;
        r.matrix_changes += same_matrix ? 0 : 1;
        r.content_changes += same_content ? 0 : 1;
        if (same_matrix && !same_content) r.unchanged_matrix_but_content_differs += 1;
      }
    }
    previous = std::move(map);
    previous_cascades = f.sun_shadow;
  }
  return r;
}

TEST_F(VulkanTest, StabilisedCascadesDoNotShimmerUnderSubTexelMotionAndTheNaiveFitDoes) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {160, 90});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  ASSERT_GT(compute_sun_shadow(field_view({0, 3, 6}, 0, -0.2f), field_sun(), 0, glm::dvec3(0.0)).texel_world[0], 0.016f)
      << "the motion must stay under one texel of the finest cascade";
  const ShimmerResult stable = run_shimmer(renderer, field, *scene, true);
  EXPECT_EQ(stable.unchanged_matrix_but_content_differs, 0);
  EXPECT_LE(stable.matrix_changes, 2 * 4) << "more than two whole-texel moves per cascade";
  EXPECT_LE(stable.content_changes, stable.matrix_changes);
  const ShimmerResult naive = run_shimmer(renderer, field, *scene, false);
  EXPECT_GE(naive.content_changes, naive.pairs * 9 / 10)
      << "the naive fit was expected to change the maps on nearly every frame: " << naive.content_changes << " of "
      << naive.pairs;
  std::printf("shimmer: stabilised %d of %d cascade frames changed (%d whole-texel moves); naive %d of %d\n",
              stable.content_changes, stable.pairs, stable.matrix_changes, naive.content_changes, naive.pairs);
}

TEST_F(VulkanTest, SkyIsDrawnWhereNoGeometryIsAndOnlyThere) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  FrameDescription f = field_frame(field.asset, *scene, field_view({0, 3, 6}, 0, 0.25f), field_sun());
  f.background = glm::vec3(0.0f);
  renderer.render(f, *scene);
  const HostImage without = renderer.read_output();
  f.sky.enabled = true;
  f.sky.zenith = glm::vec3(0.1f, 0.2f, 0.8f);
  f.sky.horizon = glm::vec3(0.8f, 0.8f, 0.7f);
  f.sky.sun_disc = 0.0f;
  renderer.render(f, *scene);
  const HostImage with = renderer.read_output();
  const std::vector<float> depth = renderer.read_depth();
  int sky = 0, geometry = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const auto* a = reinterpret_cast<const uint8_t*>(&without.pixels[i * 4]);
    const auto* b = reinterpret_cast<const uint8_t*>(&with.pixels[i * 4]);
    if (depth[i] >= 1.0f) {
      ++sky;
      ASSERT_EQ(a[0] + a[1] + a[2], 0) << "background expected black without the sky";
      ASSERT_GT(b[2], 40) << "sky pixel " << i << " not drawn";
    } else {
      ++geometry;
      ASSERT_EQ(std::memcmp(a, b, 4), 0) << "the sky changed geometry pixel " << i;
    }
  }
  EXPECT_GT(sky, 1000);
  EXPECT_GT(geometry, 1000);
  // Up is bluer than the horizon: the top row leans to the zenith colour.
  const auto* top = reinterpret_cast<const uint8_t*>(&with.pixels[(kW / 2) * 4]);
  EXPECT_GT(int(top[2]) - int(top[0]), 30);
}

TEST_F(VulkanTest, OneToFourCascadesAllRenderAndSplitTheView) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  for (uint32_t count = 1; count <= 4; ++count) {
    const FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun(count));
    renderer.settings().view = GBufferView::albedo;
    renderer.render(f, *scene);
    const HostImage albedo = renderer.read_output();
    renderer.settings().view = GBufferView::cascades;
    const FrameStats stats = renderer.render(f, *scene);
    EXPECT_EQ(stats.cascades, count);
    // The view multiplies albedo by a tint per cascade (red, green, blue, yellow; white past
    // the last): divide it out and count the cascades seen.
    const HostImage tinted = renderer.read_output();
    const glm::vec3 tints[5] = {{1, 0.25f, 0.25f}, {0.25f, 1, 0.25f}, {0.3f, 0.45f, 1}, {1, 1, 0.25f}, {1, 1, 1}};
    int seen[5] = {};
    for (std::size_t i = 0; i < tinted.pixels.size(); i += 4) {
      glm::vec3 a, t;
      for (int k = 0; k < 3; ++k) {
        a[k] = srgb_to_linear(float(albedo.pixels[i + k]) / 255.0f);
        t[k] = srgb_to_linear(float(tinted.pixels[i + k]) / 255.0f);
      }
      if (a.x + a.y + a.z < 0.1f) continue;  // sky
      int best = 0;
      for (int k = 1; k < 5; ++k)
        if (glm::length(t / a - tints[k]) < glm::length(t / a - tints[best])) best = k;
      seen[best] += 1;
    }
    for (uint32_t c = 0; c < 4; ++c) {
      if (c < count)
        EXPECT_GT(seen[c], 200) << "cascade " << c << " of " << count << " covers too little of the view";
      else
        EXPECT_EQ(seen[c], 0) << "cascade " << c << " drawn with only " << count << ": " << seen[0] << " " << seen[1]
                              << " " << seen[2] << " " << seen[3] << " " << seen[4];
    }
  }
}

TEST_F(VulkanTest, FrameNamingACascadePrimitiveTheSceneLacksIsRejectedBeforeRecording) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {64, 64});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun());
  f.sun_shadow.parts[2].push_back(DrawPart{9999, 0});
  try {
    renderer.render(f, *scene);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sun cascade"), std::string::npos) << e.what();
  }
  // The renderer is still usable.
  f.sun_shadow.parts[2].pop_back();
  EXPECT_EQ(renderer.render(f, *scene).cascades, 4u);
}

TEST_F(VulkanTest, TwoLightsNamingOneShadowListAreRejected) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {64, 64});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun());
  ShadowList list;
  list.parts = f.opaque;
  f.shadow_lists.push_back(list);
  LocalLight light;
  light.cast_shadows = true;
  light.shadow_list = 0;
  f.lights = {light, light};
  try {
    renderer.render(f, *scene);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("light 1 names shadow list 0"), std::string::npos) << e.what();
  }
}

// Skip what a scene does not need (issue 9): the sun's passes exist only for a sun, and its
// cascades only when something casts into them.
bool recorded(const FrameStats& stats, const char* pass) {
  for (const PassStats& p : stats.passes)
    if (std::string(p.name) == pass) return p.recorded;
  ADD_FAILURE() << "no pass " << pass;
  return false;
}

TEST_F(VulkanTest, AFrameWithoutASunRecordsNoSunPasses) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun());
  const FrameStats with_sun = renderer.render(f, *scene);
  EXPECT_TRUE(recorded(with_sun, "sun_shadow"));
  EXPECT_TRUE(with_sun.sun_stencil);
  f.suns.clear();
  f.sun_shadow = SunShadow{};
  const FrameStats without = renderer.render(f, *scene);
  EXPECT_FALSE(recorded(without, "sun_shadow"));
  EXPECT_FALSE(without.sun_stencil);
  EXPECT_EQ(without.cascades, 0u);
  EXPECT_EQ(without.cascade_draws, 0u);
}

TEST_F(VulkanTest, ASunWithoutCastersRendersNoCascadesAndTheSameImage) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField field;
  const auto scene = renderer.upload(field.asset);
  // Looking up at the sky: no part casts into the cascades the view needs. The frame with
  // empty cascade lists must equal the same sun without shadows, with no cascade pass.
  FrameDescription f = field_frame(field.asset, *scene, kFieldView, field_sun());
  for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c].clear();
  const FrameStats empty = renderer.render(f, *scene);
  const HostImage empty_image = renderer.read_output();
  EXPECT_FALSE(recorded(empty, "sun_shadow"));
  EXPECT_EQ(empty.cascades, 0u);
  FrameDescription unshadowed = f;
  unshadowed.suns[0].cast_shadows = false;
  unshadowed.sun_shadow = SunShadow{};
  renderer.render(unshadowed, *scene);
  EXPECT_EQ(renderer.read_output().pixels, empty_image.pixels);
}

// An interior view: every visible surface has sun occlusion 0, so no pixel can receive the
// sun. The sun's reach query finds none and the device runs none of the cascades' draws (its
// pipeline statistics say so); the image is the
// one without the sun's shadows. Outdoors the same query lets them run.
TEST_F(VulkanTest, CascadesAreSkippedWhenNoPixelCanReceiveTheSun) {
  PipelineCache cache(context(), "");
  DeferredRenderer renderer(context(), cache, {kW, kH});
  const BoxField outdoors;
  SceneAsset indoors = outdoors.asset;
  for (MaterialAsset& m : indoors.materials) m.sun_occlusion = 0.0f;
  const auto out_scene = renderer.upload(outdoors.asset);
  const auto in_scene = renderer.upload(indoors);
  const FrameStats outside = renderer.render(field_frame(outdoors.asset, *out_scene, kFieldView, field_sun()), *out_scene);
  EXPECT_EQ(outside.cascades, 4u);
  EXPECT_FALSE(outside.cascades_lit_nothing);
  if (outside.observed) {  // the device ran the cascades' draws
    EXPECT_GT(outside.cascade_vertices, 0u);
  }
  FrameDescription f = field_frame(indoors, *in_scene, kFieldView, field_sun());
  const FrameStats inside = renderer.render(f, *in_scene);
  EXPECT_EQ(inside.sun_marked_pixels, 0u);
  if (context().info().conditional_rendering) {
    EXPECT_TRUE(inside.cascades_lit_nothing);
    if (inside.observed) {  // and ran none of them
      EXPECT_EQ(inside.cascade_vertices, 0u);
    }
  }
  const HostImage image = renderer.read_output();
  f.suns[0].cast_shadows = false;
  f.sun_shadow = SunShadow{};
  renderer.render(f, *in_scene);
  EXPECT_EQ(renderer.read_output().pixels, image.pixels);
}

}  // namespace
}  // namespace halogen::render
