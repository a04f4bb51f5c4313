// Light accumulation with stencil volumes, occlusion queries and conditional rendering:
// goldens of point, spot and sun lights, and the per-light statistics checked against the
// geometry they light.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

MaterialAsset matte(glm::vec3 color, float roughness = 0.7f) {
  MaterialAsset m;
  m.base_color = glm::vec4(color, 1.0f);
  m.metallic = 0.0f;
  m.roughness = roughness;
  return m;
}

// A 20 x 20 floor, optionally with a wall (a box at z = -2) between the camera and z < -2.
SceneAsset floor_scene(bool wall) {
  SceneAsset s;
  const uint32_t grey = add_material(s, matte(glm::vec3(0.6f)));
  add_plane(s, 20.0f, glm::mat4(1.0f), grey);
  if (wall) add_box(s, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 3.0f, -2.0f}), grey);
  return s;
}

FrameDescription frame_for(const SceneAsset& asset, const GpuScene& scene, glm::vec3 eye, glm::vec3 target) {
  FrameDescription f;
  const glm::mat4 camera_world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
  f.view = make_view(camera_world, 0.9f, float(kW) / float(kH), 0.1f, 60.0f);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.02f);
  return f;
}

LocalLight point(glm::vec3 p, float radius, glm::vec3 color, float intensity = 1.5f) {
  LocalLight l;
  l.position = p;
  l.radius = radius;
  l.color = color;
  l.intensity = intensity;
  return l;
}

struct Fixture {
  PipelineCache cache;
  DeferredRenderer renderer;
  Fixture(const Context& ctx, uint32_t w = kW, uint32_t h = kH) : cache(ctx, ""), renderer(ctx, cache, {w, h}) {}
};

// The talk's stencil volumes (not the adaptive default, which tiles these 64): every light's
// occlusion query counts the pixels it lit.
void light_grid_test(const Context& ctx, uint32_t w, uint32_t h, const char* golden) {
  Fixture fx(ctx, w, h);
  fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 9.0f, 12.0f}, {0.0f, 0.0f, 0.5f});
  f.view = make_view(glm::inverse(f.view.view), 0.9f, float(w) / float(h), 0.1f, 60.0f);
  for (int z = 0; z < 8; ++z)
    for (int x = 0; x < 8; ++x) {
      const glm::vec3 c(0.3f + 0.7f * float(x) / 7.0f, 0.3f + 0.7f * float(z) / 7.0f, 1.0f - 0.6f * float(x) / 7.0f);
      f.lights.push_back(point({-7.0f + 2.0f * x, 0.4f, -7.0f + 2.0f * z}, 1.2f, c));
    }
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 64u);
  EXPECT_EQ(stats.lights_lit_nothing, 0u);
  for (const LightStats& l : stats.lights) EXPECT_GT(l.lit_pixels, 0u);
  const auto r = testing::check_golden(golden, fx.renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(VulkanTest, GridOf64SmallPointLightsOverAFloorMatchesGolden) { light_grid_test(context(), kW, kH, "light_grid_64"); }

TEST_F(VulkanTest, GridOf64SmallPointLightsAt1280x720MatchesGolden) {
  light_grid_test(context(), 1280, 720, "light_grid_64_1280x720");
}

TEST_F(VulkanTest, FlightHelmetUnderPointSpotAndSunMatchesGolden) {
  Fixture fx(context());
  const SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = render::smoke_frame(asset, float(kW) / float(kH));
  f.suns[0].intensity = 0.4f;
  f.lights.push_back(point({0.25f, 0.45f, 0.3f}, 0.6f, {1.0f, 0.45f, 0.2f}, 2.0f));
  LocalLight spot;
  spot.type = LocalLightType::spot;
  spot.position = {-0.4f, 0.7f, 0.4f};
  spot.direction = glm::normalize(glm::vec3(0.4f, -0.35f, -0.4f));
  spot.radius = 1.5f;
  spot.color = {0.3f, 0.6f, 1.0f};
  spot.intensity = 2.0f;
  spot.inner_angle = 0.2f;
  spot.outer_angle = 0.35f;
  f.lights.push_back(spot);
  const FrameStats stats = fx.renderer.render(f, *scene);
  EXPECT_GT(stats.lights.at(0).lit_pixels, 0u);
  EXPECT_GT(stats.lights.at(1).lit_pixels, 0u);
  const auto r = testing::check_golden("flighthelmet_point_spot_sun", fx.renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(VulkanTest, CornellBoxLitByPointSpotAndSunMatchesGolden) {
  Fixture fx(context());
  const SceneAsset asset = load_gltf(render::asset_path("gltf/CornellBox/CornellBox.glb"));
  const auto scene = fx.renderer.upload(asset);
  const Bounds b = asset.world_bounds();
  FrameDescription f;
  f.view = frame_bounds(b.min, b.max, {0.0f, 0.0f, 1.0f}, 0.8f, float(kW) / float(kH));
  scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
  const glm::vec3 centre = 0.5f * (b.min + b.max);
  const float size = glm::length(b.max - b.min);
  f.lights.push_back(point(centre + glm::vec3(0.0f, 0.25f, 0.0f) * size, 0.8f * size, {1.0f, 0.9f, 0.75f}, 1.2f));
  LocalLight spot = point(centre + glm::vec3(-0.2f, 0.1f, 0.35f) * size, 0.9f * size, {0.4f, 0.7f, 1.0f}, 1.5f);
  spot.type = LocalLightType::spot;
  spot.direction = glm::normalize(glm::vec3(0.5f, -0.6f, -1.0f));
  spot.outer_angle = 0.3f;
  spot.inner_angle = 0.2f;
  f.lights.push_back(spot);
  f.suns.push_back({glm::normalize(glm::vec3(0.2f, -0.3f, -1.0f)), glm::vec3(1.0f, 0.8f, 0.6f), 0.3f});
  f.ambient = glm::vec3(0.03f);
  const FrameStats stats = fx.renderer.render(f, *scene);
  EXPECT_GT(stats.lights.at(0).lit_pixels, 0u);
  EXPECT_GT(stats.lights.at(1).lit_pixels, 0u);
  const auto r = testing::check_golden("cornellbox_point_spot_sun", fx.renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

// Counts pixels whose rebuilt world position lies within `radius_scale * radius` of `light`.
uint64_t cpu_pixels_inside(const std::vector<float>& depth, const View& view, const LocalLight& light,
                           float radius_scale) {
  const glm::mat4 inv = glm::inverse(view.proj * view.view);
  uint64_t count = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const float d = encoding::world_depth_from_stored(depth[std::size_t(y) * kW + x]);
      if (d >= 1.0f) continue;
      const glm::vec4 clip((x + 0.5f) / kW * 2.0f - 1.0f, (y + 0.5f) / kH * 2.0f - 1.0f, d, 1.0f);
      const glm::vec4 world = inv * clip;
      if (glm::length(glm::vec3(world) / world.w - light.position) <= light.radius * radius_scale) ++count;
    }
  return count;
}

TEST_F(VulkanTest, QueryLitPixelCountMatchesCpuCountOfPixelsInsideTheVolume) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 4.0f, 6.0f}, {0.0f, 0.0f, 0.0f});
  f.lights.push_back(point({0.5f, 0.5f, 0.0f}, 2.0f, glm::vec3(1.0f)));
  f.lights.push_back(point({-2.0f, 0.2f, 1.5f}, 1.0f, glm::vec3(1.0f)));
  const FrameStats stats = fx.renderer.render(f, *scene);
  const std::vector<float> depth = fx.renderer.read_depth();
  const VolumeMesh sphere = unit_sphere_volume(2);
  const float outer = glm::length(sphere.vertices[0]);  // the polyhedron reaches this far out
  for (std::size_t i = 0; i < f.lights.size(); ++i) {
    const uint64_t lower = cpu_pixels_inside(depth, f.view, f.lights[i], 1.0f);
    const uint64_t upper = cpu_pixels_inside(depth, f.view, f.lights[i], outer);
    const uint64_t counted = stats.lights[i].lit_pixels;
    std::printf("light %zu: query %llu, cpu sphere %llu, cpu circumscribed %llu\n", i, (unsigned long long)counted,
                (unsigned long long)lower, (unsigned long long)upper);
    EXPECT_TRUE(stats.lights[i].marked);
    EXPECT_GT(lower, 100u);
    // Rasterisation differs from the CPU test at edge pixels: allow 2 % around the bounds.
    EXPECT_GE(double(counted), 0.98 * double(lower));
    EXPECT_LE(double(counted), 1.02 * double(upper) + 2.0);
  }
}

TEST_F(VulkanTest, LightBehindAWallLightsNothingAndItsShadingIsSkipped) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(true);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 2.0f, 6.0f}, {0.0f, 1.5f, 0.0f});
  f.lights.push_back(point({0.0f, 1.5f, -5.0f}, 1.5f, glm::vec3(1.0f)));  // hidden by the wall
  f.lights.push_back(point({0.0f, 0.5f, 2.0f}, 1.5f, glm::vec3(1.0f)));   // visible
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 2u);
  EXPECT_EQ(stats.lights[0].lit_pixels, 0u);
  EXPECT_GT(stats.lights[1].lit_pixels, 0u);
  EXPECT_EQ(stats.lights_lit_nothing, 1u);
  if (context().info().conditional_rendering) {
    EXPECT_TRUE(stats.lights[0].lit_nothing);
    EXPECT_FALSE(stats.lights[1].lit_nothing);
  }
  // What the device ran (pipeline statistics): nothing for the hidden light, whose draws are
  // predicated on its query; the visible one's volume and pixels.
  if (stats.observed && context().info().conditional_rendering) {
    EXPECT_EQ(stats.lights[0].shading_vertices, 0u);
    EXPECT_EQ(stats.lights[0].shading_fragments, 0u);
    EXPECT_GT(stats.lights[1].shading_vertices, 0u);
    EXPECT_GT(stats.lights[1].shading_fragments, 100u);
  }
  // The hidden light adds nothing: the image equals the one without it.
  const HostImage with_hidden = fx.renderer.read_output();
  f.lights.erase(f.lights.begin());
  fx.renderer.render(f, *scene);
  const auto r = testing::compare_images(with_hidden, fx.renderer.read_output(), {0.0f, 0.0f, 0.0f});
  EXPECT_TRUE(r.passed) << r.message;
}

// A light behind the camera (its volume entirely behind the eye) costs no shading: its query
// finds nothing, conditional rendering skips its shading, no pixel is counted as shaded, and
// the image equals the one without it.
TEST_F(VulkanTest, LightBehindTheCameraLightsNothingAndItsShadingIsSkipped) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 2.0f, 6.0f}, {0.0f, 1.5f, 0.0f});
  f.lights.push_back(point({0.0f, 2.0f, 9.0f}, 2.0f, glm::vec3(1.0f)));  // 3 m behind the eye
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 1u);
  EXPECT_EQ(stats.lights[0].lit_pixels, 0u);
  EXPECT_EQ(stats.lights_lit_nothing, 1u);
  EXPECT_EQ(stats.pixels_shaded, 0u);
  if (context().info().conditional_rendering) {
    EXPECT_TRUE(stats.lights[0].lit_nothing);
    if (stats.observed) {  // the device ran none of its draws
      EXPECT_EQ(stats.lights[0].shading_vertices, 0u);
    }
  }
  const HostImage with_light = fx.renderer.read_output();
  f.lights.clear();
  fx.renderer.render(f, *scene);
  EXPECT_EQ(fx.renderer.read_output().pixels, with_light.pixels);
}

TEST_F(VulkanTest, CameraInsideALightVolumeStillLightsTheScene) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 1.0f, 2.0f}, {0.0f, 0.0f, -2.0f});
  f.lights.push_back(point({0.0f, 1.2f, 1.5f}, 4.0f, {1.0f, 0.8f, 0.6f}));  // the eye is inside
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 1u);
  EXPECT_TRUE(stats.lights[0].camera_inside);
  const std::vector<float> depth = fx.renderer.read_depth();
  const uint64_t lower = cpu_pixels_inside(depth, f.view, f.lights[0], 1.0f);
  EXPECT_GE(double(stats.lights[0].lit_pixels), 0.98 * double(lower));
  const auto r = testing::check_golden("camera_inside_point_light", fx.renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST(LightVolumes, SphereVolumeContainsTheUnitSphere) {
  const VolumeMesh m = unit_sphere_volume(2);
  for (std::size_t i = 0; i < m.indices.size(); i += 3) {
    const glm::vec3 a = m.vertices[m.indices[i]], b = m.vertices[m.indices[i + 1]], c = m.vertices[m.indices[i + 2]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    EXPECT_GE(glm::dot(n, a), 1.0f - 1e-5f);  // outward-facing and outside the sphere
  }
}

TEST(LightVolumes, ConeVolumeContainsTheRoundCone) {
  const VolumeMesh m = unit_cone_volume(16);
  for (int k = 0; k < 64; ++k) {  // points on the round cone's rim and axis
    const float a = 6.2831853f * k / 64.0f;
    const glm::vec3 p(0.999f * std::cos(a), 0.999f * std::sin(a), -0.999f);
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
      const glm::vec3 va = m.vertices[m.indices[i]], vb = m.vertices[m.indices[i + 1]], vc = m.vertices[m.indices[i + 2]];
      const glm::vec3 n = glm::normalize(glm::cross(vb - va, vc - va));
      ASSERT_LE(glm::dot(n, p - va), 1e-5f) << "point outside face " << i / 3;
    }
  }
}

TEST(LightVolumes, SmallDistantLightsSkipMarkingAndNearOnesDoNot) {
  LocalLight l = point({0.0f, 0.0f, -100.0f}, 1.0f, glm::vec3(1.0f));
  l.min_marked_angular_size = 0.05f;
  EXPECT_FALSE(light_volume(l, glm::vec3(0.0f), 0.1f).marked);  // 2 asin(1/100) = 0.02 rad
  l.position = {0.0f, 0.0f, -10.0f};
  EXPECT_TRUE(light_volume(l, glm::vec3(0.0f), 0.1f).marked);  // 0.2 rad
  l.position = {0.0f, 0.0f, -0.5f};
  const LightVolume inside = light_volume(l, glm::vec3(0.0f), 0.1f);
  EXPECT_TRUE(inside.camera_inside);
  EXPECT_FALSE(inside.marked);
}


TEST_F(VulkanTest, FullScreenLightPassesGiveTheSameImageAsStencilVolumes) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(true);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {1.0f, 3.0f, 7.0f}, {0.0f, 0.5f, 0.0f});
  f.lights.push_back(point({-1.5f, 0.6f, 1.0f}, 2.0f, {1.0f, 0.5f, 0.2f}));
  f.lights.push_back(point({1.5f, 1.0f, -1.0f}, 2.5f, {0.2f, 0.6f, 1.0f}));
  f.lights.push_back(point({0.0f, 2.0f, -5.0f}, 1.0f, glm::vec3(1.0f)));  // behind the wall
  LocalLight spot = point({2.0f, 2.5f, 2.0f}, 4.0f, {1.0f, 1.0f, 0.6f});
  spot.type = LocalLightType::spot;
  spot.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.3f));
  f.lights.push_back(spot);
  const FrameStats volumes = fx.renderer.render(f, *scene);
  const HostImage with_volumes = fx.renderer.read_output();
  fx.renderer.settings().lighting = render::LightingMethod::full_screen;
  const FrameStats fullscreen = fx.renderer.render(f, *scene);
  const HostImage with_fullscreen = fx.renderer.read_output();
  EXPECT_TRUE(volumes.lights[0].queried);
  EXPECT_FALSE(fullscreen.lights[0].queried);
  bool ran_query = false;
  for (const PassStats& p : fullscreen.passes)
    if (std::string(p.name) == "light_query") ran_query = p.recorded;
  EXPECT_FALSE(ran_query);
  // Volumes only drop pixels where the attenuation is exactly zero: at most rounding differs.
  const auto r = testing::compare_images(with_volumes, with_fullscreen, {1.5f / 255.0f, 0.0f, 2.0f / 255.0f});
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(VulkanTest, DebugViewShowsTheAlbedoChannel) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 3.0f, 4.0f}, {0.0f, 0.0f, 0.0f});
  fx.renderer.settings().view = GBufferView::albedo;
  fx.renderer.render(f, *scene);
  const HostImage img = fx.renderer.read_output();
  const std::size_t centre = (std::size_t(kH / 2) * kW + kW / 2) * 4;
  // Albedo 0.6 (linear) in an sRGB target reads back as 203.
  EXPECT_NEAR(int(img.pixels[centre]), 203, 1);
  fx.renderer.settings().view = GBufferView::normals;
  fx.renderer.render(f, *scene);
  const HostImage normals = fx.renderer.read_output();
  EXPECT_NE(int(normals.pixels[centre + 1]), int(img.pixels[centre + 1]));
}


TEST_F(VulkanTest, PositionRebuiltFromD24DepthMatchesTheTrueSurface) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  const glm::vec3 eye(0.0f, 2.0f, 6.0f);
  FrameDescription f = frame_for(asset, *scene, eye, {0.0f, 0.0f, -4.0f});
  fx.renderer.render(f, *scene);
  const std::vector<float> depth = fx.renderer.read_depth();
  const glm::mat4 inv_proj = glm::inverse(f.view.proj), inv_view = glm::inverse(f.view.view);
  float worst_relative = 0.0f;
  int checked = 0;
  for (uint32_t y = 0; y < kH; y += 3)
    for (uint32_t x = 0; x < kW; x += 3) {
      const float d = encoding::world_depth_from_stored(depth[std::size_t(y) * kW + x]);
      if (d >= 1.0f) continue;
      const glm::vec2 uv((x + 0.5f) / kW, (y + 0.5f) / kH);
      const glm::vec3 rebuilt = encoding::view_position_from_depth(inv_proj, uv, d);
      // The true surface: where the pixel's ray meets the floor plane y = 0.
      const glm::vec3 far_point = encoding::view_position_from_depth(inv_proj, uv, 1.0f);
      const glm::vec3 dir = glm::normalize(glm::vec3(inv_view * glm::vec4(far_point, 0.0f)));
      const float t = -eye.y / dir.y;
      const glm::vec3 truth = glm::vec3(f.view.view * glm::vec4(eye + t * dir, 1.0f));
      worst_relative = std::max(worst_relative, glm::length(rebuilt - truth) / glm::length(truth));
      ++checked;
    }
  std::printf("D24 position-from-depth: %d pixels, worst relative error %.2e (near 0.1, far 60)\n", checked,
              worst_relative);
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst_relative, 1e-4f);
}


// The shader and the C++ share gbuffer_encoding.h; this checks the bits the shader wrote.
TEST_F(VulkanTest, GBufferHoldsTheExactEncodingsTheSharedHeaderDefines) {
  Fixture fx(context());
  SceneAsset asset;
  MaterialAsset m;
  m.base_color = glm::vec4(0.8f, 0.5f, 0.2f, 1.0f);
  m.metallic = 0.25f;
  m.roughness = 0.35f;
  add_plane(asset, 20.0f, glm::mat4(1.0f), add_material(asset, m));
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 3.0f, 4.0f}, {0.0f, 0.0f, 0.0f});
  fx.renderer.render(f, *scene);
  const HostImage rt2 = fx.renderer.read_gbuffer(2);
  const HostImage rt3 = fx.renderer.read_gbuffer(3);
  const HostImage rt1 = fx.renderer.read_gbuffer(1);
  const std::size_t centre = std::size_t(kH / 2) * kW + kW / 2;
  const glm::vec3 base(0.8f, 0.5f, 0.2f);
  auto unorm8 = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  EXPECT_NEAR(int(rt2.pixels[centre * 4 + 2]), unorm8(encoding::encode_spec_power(encoding::material_spec_power(0.35f))), 1);
  EXPECT_NEAR(int(rt2.pixels[centre * 4 + 3]), unorm8(encoding::material_spec_intensity(base, 0.25f)), 1);
  EXPECT_NEAR(int(rt2.pixels[centre * 4 + 0]), 128, 1);  // a static scene: zero motion
  EXPECT_EQ(int(rt3.pixels[centre * 4 + 3]), 255);       // sun occlusion 1 (nothing baked)
  // RT3 is sRGB: linear albedo 0.6 (= 0.8 * (1 - 0.25)) stores as 203.
  EXPECT_NEAR(int(rt3.pixels[centre * 4 + 0]), 203, 1);
  // RT1: the floor's view-space normal, octahedral, as two FP16 values.
  uint32_t halves;
  std::memcpy(&halves, rt1.pixels.data() + centre * 4, 4);
  const glm::vec3 up_in_view = glm::normalize(glm::mat3(f.view.view) * glm::vec3(0, 1, 0));
  const glm::vec3 n = encoding::decode_normal_octahedral(glm::unpackHalf2x16(halves));
  EXPECT_NEAR(n.x, up_in_view.x, 2e-3f);
  EXPECT_NEAR(n.y, up_in_view.y, 2e-3f);
  EXPECT_NEAR(n.z, up_in_view.z, 2e-3f);
}


// The talk's sun pre-pass: only pixels whose G-buffer sun occlusion is above zero are shaded.
TEST_F(VulkanTest, SunPrePassMarksExactlyThePixelsWithSunOcclusionAndSkipsTheRest) {
  Fixture fx(context());
  SceneAsset asset;
  MaterialAsset open_sky, covered;
  open_sky.metallic = covered.metallic = 0.0f;
  covered.sun_occlusion = 0.0f;  // e.g. under a roof, as baking would say
  add_plane(asset, 10.0f, glm::translate(glm::mat4(1.0f), {-5.0f, 0.0f, 0.0f}), add_material(asset, covered));
  add_plane(asset, 10.0f, glm::translate(glm::mat4(1.0f), {5.0f, 0.0f, 0.0f}), add_material(asset, open_sky));
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 4.0f, 6.0f}, {0.0f, 0.0f, 0.0f});
  f.suns.push_back({glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f)), glm::vec3(1.0f), 1.0f});
  const FrameStats marked = fx.renderer.render(f, *scene);
  const HostImage with_pre_pass = fx.renderer.read_output();
  const HostImage rt3 = fx.renderer.read_gbuffer(3);
  const std::vector<float> depth = fx.renderer.read_depth();
  uint64_t geometry = 0, sunlit = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (depth[i] >= 1.0f) continue;
    ++geometry;
    sunlit += uint8_t(rt3.pixels[i * 4 + 3]) > 0 ? 1 : 0;
  }
  ASSERT_TRUE(marked.sun_stencil);
  EXPECT_EQ(marked.sun_marked_pixels, sunlit);
  const double skipped = 1.0 - double(marked.sun_marked_pixels) / double(geometry);
  std::printf("sun pre-pass: %llu of %llu geometry pixels marked, %.1f %% skipped\n",
              (unsigned long long)marked.sun_marked_pixels, (unsigned long long)geometry, 100.0 * skipped);
  EXPECT_GT(skipped, 0.3);
  EXPECT_LT(skipped, 0.7);
  // Skipping changes nothing visible: occluded pixels got no sun light anyway.
  fx.renderer.settings().sun_stencil = false;
  const FrameStats unmarked = fx.renderer.render(f, *scene);
  EXPECT_FALSE(unmarked.sun_stencil);
  const auto r = testing::compare_images(with_pre_pass, fx.renderer.read_output(), {0.0f, 0.0f, 0.0f});
  EXPECT_TRUE(r.passed) << r.message;
}


TEST_F(VulkanTest, LightCrossingTheFarPlaneLeavesTheSkyAlone) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, -1.0f});
  f.view = make_view(glm::inverse(f.view.view), 0.9f, float(kW) / float(kH), 0.1f, 8.0f);  // far plane at 8
  f.background = glm::vec3(0.1f, 0.2f, 0.3f);
  const FrameStats none = fx.renderer.render(f, *scene);
  (void)none;
  const HostImage without = fx.renderer.read_output();
  f.lights.push_back(point({0.0f, 1.0f, -8.0f}, 3.0f, glm::vec3(1.0f), 2.0f));  // straddles the far plane
  const FrameStats stats = fx.renderer.render(f, *scene);
  const HostImage with = fx.renderer.read_output();
  const std::vector<float> depth = fx.renderer.read_depth();
  // The query counts floor pixels inside the volume, never the sky behind it.
  const uint64_t upper = cpu_pixels_inside(depth, f.view, f.lights[0], glm::length(unit_sphere_volume(2).vertices[0]));
  EXPECT_LE(double(stats.lights[0].lit_pixels), 1.02 * double(upper) + 2.0);
  int sky = 0, changed = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (depth[i] < 1.0f) continue;
    ++sky;
    for (int c = 0; c < 3; ++c) changed += with.pixels[i * 4 + c] != without.pixels[i * 4 + c] ? 1 : 0;
  }
  EXPECT_GT(sky, 1000);
  EXPECT_EQ(changed, 0) << "the light added to sky pixels";
}

// glTF alphaMode MASK: the geometry pass discards a masked material's fragments below the cutoff
// (its pipelines can discard), while every other material goes through pipelines that cannot
// (so lavapipe tests depth before the shader) and draws whatever its alpha. A green pane of
// alpha 0.3 in front of a red wall, both emissive so no light is needed: masked, the wall shows
// through; opaque, the pane covers it.
TEST_F(VulkanTest, AlphaMaskedMaterialsAreCutAwayBelowTheirCutoffAndOpaqueOnesAreNot) {
  for (const bool masked : {true, false}) {
    Fixture fx(context());
    SceneAsset asset = floor_scene(false);
    MaterialAsset wall = matte(glm::vec3(0.0f));
    wall.emissive = {1.0f, 0.0f, 0.0f};
    add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -2.0f}), add_material(asset, wall));
    MaterialAsset pane = matte(glm::vec3(0.0f));
    pane.base_color.a = 0.3f;
    pane.emissive = {0.0f, 1.0f, 0.0f};
    pane.alpha_mask = masked;
    pane.alpha_cutoff = 0.5f;
    add_box(asset, {3.0f, 3.0f, 0.05f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, 2.0f}), add_material(asset, pane));
    const auto scene = fx.renderer.upload(asset);
    ASSERT_EQ(scene->material_alpha_masked(2), masked);
    const FrameDescription f = frame_for(asset, *scene, {0.0f, 1.5f, 6.0f}, {0.0f, 1.5f, 0.0f});
    fx.renderer.render(f, *scene);
    const HostImage out = fx.renderer.read_output();
    const std::byte* centre = out.pixels.data() + ((kH / 2) * kW + kW / 2) * out.bytes_per_pixel();
    const int red = std::to_integer<int>(centre[0]), green = std::to_integer<int>(centre[1]);
    if (masked) {
      EXPECT_GT(red, 200) << "the wall behind the cut-away pane";
      EXPECT_LT(green, 20);
    } else {
      EXPECT_GT(green, 200) << "the opaque pane";
      EXPECT_LT(red, 20);
    }
  }
}

}  // namespace
}  // namespace halogen::render
