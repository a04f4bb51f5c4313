// Claims of docs/RENDERING.md ("Light accumulation") checked in the pixels, not in the renderer's
// own counts (issue 26):
// - "Attenuation is (1 - (d/r)^2)^2": the irradiance a point light leaves in RT0's intensity
//   channel, pixel by pixel over a floor, against that formula evaluated here (not the shared
//   header's light_attenuation, which the shader compiles too);
// - "Light volumes use depth clamp, so back faces beyond the far plane still mark": a light
//   straddling the far plane lights the floor in front of the plane exactly as a full-screen
//   pass per light does (no volume, no stencil);
// - lights that light nothing add nothing: a light floating in front of a wall, touching no
//   surface, and one behind the wall leave every pixel as it was without them;
// - the sun ("The shadow fades out over the last tenth of the shadow distance"): the fraction of
//   the sun a long wall's shadow lets through, pixel by pixel along the shadow, is 0 before
//   0.9 x the shadow distance, rises linearly to 1 at it, and is 1 beyond.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/cascades.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 320, kH = 180;

struct Fixture {
  PipelineCache cache;
  DeferredRenderer renderer;
  explicit Fixture(const Context& ctx) : cache(ctx, ""), renderer(ctx, cache, {kW, kH}) {}
};

// A 20 x 20 grey floor at y = 0, and a wall 6 m wide and 6 m high at z = -2 when asked.
SceneAsset floor_scene(bool wall) {
  SceneAsset s;
  MaterialAsset grey;
  grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  grey.roughness = 0.7f;
  const uint32_t m = add_material(s, grey);
  add_plane(s, 20.0f, glm::mat4(1.0f), m);
  if (wall) add_box(s, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 3.0f, -2.0f}), m);
  return s;
}

FrameDescription frame_for(const SceneAsset& asset, const GpuScene& scene, glm::vec3 eye, glm::vec3 target,
                           float zfar = 60.0f) {
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), 0.9f, float(kW) / float(kH), 0.1f, zfar);
  scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
  f.ambient = glm::vec3(0.0f);
  return f;
}

LocalLight point(glm::vec3 p, float radius, float intensity) {
  LocalLight l;
  l.position = p;
  l.radius = radius;
  l.color = glm::vec3(1.0f);
  l.intensity = intensity;
  return l;
}

// World position of pixel (x, y) rebuilt from the stored depth, or nullopt for the sky.
std::optional<glm::vec3> world_at(const std::vector<float>& depth, const View& view, uint32_t x, uint32_t y) {
  const float d = encoding::world_depth_from_stored(depth[std::size_t(y) * kW + x]);
  if (d >= 1.0f) return std::nullopt;
  const glm::vec4 clip((x + 0.5f) / kW * 2.0f - 1.0f, (y + 0.5f) / kH * 2.0f - 1.0f, d, 1.0f);
  const glm::vec4 w = glm::inverse(view.proj * view.view) * clip;
  return glm::vec3(w) / w.w;
}

// The docs' attenuation, written out here on purpose.
double documented_attenuation(double d, double r) {
  const double x = std::max(0.0, 1.0 - (d * d) / (r * r));
  return x * x;
}

TEST_F(VulkanTest, PointLightIrradianceOnAFloorFallsOffAsOneMinusDistanceOverRadiusSquaredSquared) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 6.0f, 5.0f}, {0.0f, 0.0f, 0.0f});
  const LocalLight light = point({0.3f, 1.0f, -0.2f}, 3.0f, 1.6f);
  f.lights.push_back(light);
  fx.renderer.render(f, *scene);
  const HostImage rt0 = fx.renderer.read_gbuffer(0);  // A: luminance of the irradiance / 2, linear 8 bits
  const std::vector<float> depth = fx.renderer.read_depth();
  int checked = 0, inner = 0, outside = 0;
  double worst = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const auto p = world_at(depth, f.view, x, y);
      if (!p) continue;
      const glm::vec3 to_light = light.position - *p;
      const double d = glm::length(to_light);
      // White light: the irradiance's luminance is intensity x attenuation x cos (floor normal +Y).
      const double expected = 0.5 * light.intensity * documented_attenuation(d, light.radius) * std::max(0.0, double(to_light.y) / d);
      const double stored = std::to_integer<int>(rt0.pixels[(std::size_t(y) * kW + x) * 4 + 3]) / 255.0;
      worst = std::max(worst, std::abs(stored - expected));
      ASSERT_NEAR(stored, expected, 1.01 / 255.0) << "pixel " << x << "," << y << " at distance " << d;
      ++checked;
      if (d < 0.5 * light.radius) ++inner;
      if (d > light.radius) ++outside;
    }
  std::printf("%d floor pixels, worst |stored - documented| %.2f/255 (%d within r/2, %d beyond r)\n", checked,
              worst * 255.0, inner, outside);
  EXPECT_GT(inner, 500);
  EXPECT_GT(outside, 10000);
}

// The far plane at 8 m cuts the light's volume: its back faces lie beyond the plane.
TEST_F(VulkanTest, ALightStraddlingTheFarPlaneLightsTheFloorInFrontOfItAsAFullScreenPassDoes) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(false);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 1.0f, 0.0f}, {0.0f, 0.6f, -1.0f}, 8.0f);
  f.lights.push_back(point({0.0f, 0.6f, -7.5f}, 2.5f, 2.0f));
  const FrameStats volumes = fx.renderer.render(f, *scene);
  ASSERT_TRUE(volumes.lights.at(0).marked);
  const HostImage with_volumes = fx.renderer.read_output();
  const std::vector<float> depth = fx.renderer.read_depth();
  fx.renderer.settings().lighting = LightingMethod::full_screen;
  fx.renderer.render(f, *scene);
  const HostImage full_screen = fx.renderer.read_output();
  int lit = 0, differ = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const auto p = world_at(depth, f.view, x, y);
      if (!p || glm::length(*p - f.lights[0].position) > 0.9f * f.lights[0].radius) continue;
      ++lit;
      const std::size_t i = (std::size_t(y) * kW + x) * 4;
      for (int c = 0; c < 3; ++c) differ += std::abs(int(with_volumes.pixels[i + c]) - int(full_screen.pixels[i + c])) > 1;
    }
  EXPECT_GT(lit, 1000) << "the light reaches too little of the floor in front of the far plane";
  EXPECT_EQ(differ, 0) << "of " << lit << " floor pixels inside the light, the volume left some unlit";
}

// Neither a light in the air in front of a wall (its volume touches no surface: every
// surface behind it lies beyond its back faces) nor one behind the wall changes a pixel.
TEST_F(VulkanTest, LightsThatTouchNoVisibleSurfaceLeaveEveryPixelAsItWas) {
  Fixture fx(context());
  const SceneAsset asset = floor_scene(true);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {0.0f, 2.0f, 6.0f}, {0.0f, 2.0f, 0.0f});
  f.ambient = glm::vec3(0.05f);
  f.lights.push_back(point({1.0f, 0.5f, 1.0f}, 3.0f, 1.5f));  // lights the floor and wall it reaches
  fx.renderer.render(f, *scene);
  const HostImage without = fx.renderer.read_output();
  f.lights.push_back(point({0.0f, 2.5f, 1.0f}, 0.8f, 2.0f));   // in the air, 2.2 m in front of the wall
  f.lights.push_back(point({0.0f, 2.0f, -4.0f}, 1.5f, 2.0f));  // behind the wall
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 3u);
  EXPECT_GT(stats.lights[0].lit_pixels, 0u);
  const HostImage with = fx.renderer.read_output();
  const auto r = testing::compare_images(with, without, {0.0f, 0.0f, 0.0f});
  EXPECT_TRUE(r.passed) << r.message;
}

// A wall 6 m high along the view's depth throws a 6 m wide shadow band on the floor, seen from
// above so that view depths 29 to 49 m cross the image; the shadow distance is 40 m.
TEST_F(VulkanTest, TheSunsShadowFadesOutOverTheLastTenthOfTheShadowDistance) {
  Fixture fx(context());
  SceneAsset asset;
  MaterialAsset grey;
  grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  grey.roughness = 0.9f;
  const uint32_t m = add_material(asset, grey);
  add_plane(asset, 160.0f, glm::mat4(1.0f), m);
  add_box(asset, {0.1f, 3.0f, 60.0f}, glm::translate(glm::mat4(1.0f), {0.0f, 3.0f, -40.0f}), m);
  const auto scene = fx.renderer.upload(asset);
  FrameDescription f = frame_for(asset, *scene, {-3.0f, 30.0f, -20.0f}, {-3.0f, 0.0f, -45.0f}, 120.0f);
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-1.0f, -1.0f, 0.0f));  // shadow towards -x, as wide as the wall is high
  sun.intensity = 1.0f;
  sun.cascades.shadow_distance = 40.0f;
  f.suns.push_back(sun);
  fx.renderer.render(f, *scene);
  const HostImage unshadowed = fx.renderer.read_gbuffer(0);
  f.suns[0].cast_shadows = true;
  f.sun_shadow = compute_sun_shadow(f.view, f.suns[0], 0, glm::dvec3(0.0));
  for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c] = f.opaque;
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.cascades, 4u);
  const float end = f.sun_shadow.split_far[f.sun_shadow.count - 1];
  EXPECT_FLOAT_EQ(end, 40.0f);
  const HostImage shadowed = fx.renderer.read_gbuffer(0);
  const std::vector<float> depth = fx.renderer.read_depth();
  int before = 0, ramp = 0, beyond = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const auto p = world_at(depth, f.view, x, y);
      if (!p || p->y > 0.01f || p->x < -5.0f || p->x > -1.0f) continue;  // the floor inside the band
      const std::size_t i = (std::size_t(y) * kW + x) * 4 + 3;             // RT0 A: the irradiance
      const double lit = std::to_integer<int>(unshadowed.pixels[i]), got = std::to_integer<int>(shadowed.pixels[i]);
      ASSERT_GT(lit, 50.0);
      const double through = got / lit;
      const double v = -(f.view.view * glm::vec4(*p, 1.0f)).z;
      const double documented = std::clamp((v - 0.9 * end) / (0.1 * end), 0.0, 1.0);
      if (v < 0.9 * end - 1.0) {
        ++before;
        ASSERT_LT(through, 0.03) << "view depth " << v << " m: the shadow already fades";
      } else if (v > 0.9 * end + 0.3 && v < end - 0.3) {
        ++ramp;
        ASSERT_NEAR(through, documented, 0.08) << "view depth " << v << " m";
      } else if (v > end + 0.5) {
        ++beyond;
        ASSERT_GT(through, 0.97) << "view depth " << v << " m: shadow beyond the shadow distance";
      }
    }
  std::printf("band pixels: %d before the fade, %d in it, %d beyond the shadow distance\n", before, ramp, beyond);
  EXPECT_GT(before, 500);
  EXPECT_GT(ramp, 200);
  EXPECT_GT(beyond, 500);
}

}  // namespace
}  // namespace halogen::render
