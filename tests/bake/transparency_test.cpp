// Transparent (alpha-blended) surfaces in the bake: shadow rays and paths pass through them
// attenuated by (1 - opacity) x tint (trace_scene.h), so a level's glass lets light through
// instead of casting a black shadow. Answers worked out from the geometry: a point light behind
// a 30 %-opaque pane lights the floor at 70 % of the exact irradiance, a tinted pane filters
// its colour, the sky seen through a pane is dimmed by the same factor.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/bake/lightmap.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"
#include "test_scenes.h"

namespace halogen::bake {
namespace {

using testing::matte;

jobs::SchedulerConfig workers(uint32_t n) {
  jobs::SchedulerConfig c;
  c.threads = n;
  return c;
}

render::MaterialAsset glass(float opacity, glm::vec3 tint = glm::vec3(1.0f)) {
  render::MaterialAsset m = matte(tint, 0.05f);
  m.base_color.a = opacity;
  m.alpha_blend = true;
  return m;
}

// Calls fn(world position, texel) for every texel of `part` whose centre lies strictly inside
// one of its chart triangles.
template <class Fn>
void for_each_texel(const Lightmap& map, const TraceScene& scene, uint32_t part, Fn&& fn) {
  for (const Chart& chart : map.layout.charts)
    for (uint32_t t = chart.first_triangle; t < chart.first_triangle + chart.triangle_count; ++t) {
      const ChartTriangle& ct = map.layout.triangles[t];
      if (ct.part != part) continue;
      const auto p = scene.triangle_positions(ct.part, ct.triangle);
      for (uint32_t y = chart.origin.y; y < chart.origin.y + chart.size.y; ++y)
        for (uint32_t x = chart.origin.x; x < chart.origin.x + chart.size.x; ++x) {
          const glm::vec2 c(float(x) + 0.5f, float(y) + 0.5f), e1 = ct.uv[1] - ct.uv[0], e2 = ct.uv[2] - ct.uv[0], d = c - ct.uv[0];
          const float det = e1.x * e2.y - e1.y * e2.x;
          const float u = (d.x * e2.y - d.y * e2.x) / det, v = (e1.x * d.y - e1.y * d.x) / det;
          if (u < 0.001f || v < 0.001f || u + v > 0.999f) continue;
          fn((1.0f - u - v) * p[0] + u * p[1] + v * p[2], map.texel(chart.page, x, y));
        }
    }
}

// A floor (part 0), a 2 x 2 m pane (a 2 cm thick box) 1 m above it and a point light 2 m up.
struct PaneScene {
  render::SceneAsset asset;
  StaticLights lights;
  render::LocalLight light;
  explicit PaneScene(const render::MaterialAsset& pane) {
    render::add_plane(asset, 6.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
    render::add_box(asset, {1.0f, 0.01f, 1.0f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.0f, 0.0f}),
                    render::add_material(asset, pane));
    light.position = {0.0f, 2.0f, 0.0f};
    light.radius = 4.0f;
    light.intensity = 2.0f;
    lights.lights.push_back(light);
  }
  float exact(glm::vec3 p) const {  // the unshadowed irradiance (renderer units) on the floor
    const glm::vec3 to = light.position - p;
    const float d = glm::length(to), f = std::max(0.0f, 1.0f - d * d / (light.radius * light.radius));
    return light.intensity * f * f * to.y / d;
  }
  // Whether the segment from p to the light crosses the pane (grown by `grow`).
  bool behind_pane(glm::vec3 p, float grow) const {
    const glm::vec3 at = p + (light.position - p) * ((1.0f - p.y) / (light.position.y - p.y));
    return std::abs(at.x) < 1.0f + grow && std::abs(at.z) < 1.0f + grow;
  }
};

Lightmap bake_floor(const PaneScene& s, const TraceScene& scene) {
  jobs::JobScheduler jobs(workers(2));
  LightmapSettings settings;
  settings.samples = 0;  // the direct light alone
  settings.parts = {0};
  return bake_lightmap(jobs, scene, s.lights, settings);
}

TEST(Transparency, ALightBehindAThirtyPercentOpaquePaneLightsTheFloorAtSeventyPercent) {
  const PaneScene s(glass(0.3f));
  const TraceScene scene(s.asset, TraceScene::instance_parts(s.asset));
  const Lightmap map = bake_floor(s, scene);
  ASSERT_TRUE(map.complete);
  uint32_t through = 0, open = 0;
  for_each_texel(map, scene, 0, [&](glm::vec3 p, glm::vec4 texel) {
    if (s.exact(p) < 0.05f) return;
    if (s.behind_pane(p, -0.05f)) {
      EXPECT_NEAR(texel.r / s.exact(p), 0.7f, 0.005f) << "through the pane at " << p.x << ", " << p.z;
      through += 1;
    } else if (!s.behind_pane(p, 0.05f)) {
      EXPECT_NEAR(texel.r / s.exact(p), 1.0f, 0.005f) << "beside the pane at " << p.x << ", " << p.z;
      open += 1;
    }
  });
  EXPECT_GT(through, 100u);
  EXPECT_GT(open, 100u);
}

TEST(Transparency, ATintedPaneFiltersTheLightsColourAndAnOpaqueOneStopsIt) {
  const PaneScene tinted(glass(0.3f, {1.0f, 0.5f, 0.25f}));
  const TraceScene scene(tinted.asset, TraceScene::instance_parts(tinted.asset));
  const glm::vec3 under(0.1f, 0.0f, -0.2f);
  const glm::vec3 origin = TraceScene::offset_origin(under, {0, 1, 0});
  const glm::vec3 t = scene.transmittance({origin, tinted.light.position - origin, 0.0f, 1.0f});
  EXPECT_NEAR(t.r, 0.7f, 1e-5f);
  EXPECT_NEAR(t.g, 0.35f, 1e-5f);
  EXPECT_NEAR(t.b, 0.175f, 1e-5f);
  // Seen from above, the ray enters through the top face: the same once, never twice.
  const glm::vec3 down = scene.transmittance({tinted.light.position, under - tinted.light.position, 0.0f, 0.999f});  // short of the floor
  EXPECT_NEAR(down.r, 0.7f, 1e-5f);
  EXPECT_FALSE(scene.occluded({origin, tinted.light.position - origin, 0.0f, 1.0f}));

  const PaneScene solid(glass(1.0f));  // opacity 1: nothing passes
  const TraceScene solid_scene(solid.asset, TraceScene::instance_parts(solid.asset));
  EXPECT_TRUE(solid_scene.occluded({origin, solid.light.position - origin, 0.0f, 1.0f}));
  render::MaterialAsset stone = matte(glm::vec3(0.5f));
  stone.base_color.a = 0.3f;  // alpha without blending: opaque, as the renderer draws it
  const PaneScene opaque(stone);
  const TraceScene opaque_scene(opaque.asset, TraceScene::instance_parts(opaque.asset));
  EXPECT_EQ(opaque_scene.transmittance({origin, opaque.light.position - origin, 0.0f, 1.0f}), glm::vec3(0.0f));
}

TEST(Transparency, TwoPanesMultiplyAndTheSkySeenThroughAPaneIsDimmedByItsTransmission) {
  render::SceneAsset asset;
  render::add_plane(asset, 4.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  const uint32_t pane = render::add_material(asset, glass(0.3f));
  render::add_box(asset, {100.0f, 0.01f, 100.0f}, glm::translate(glm::mat4(1.0f), {0.0f, 0.5f, 0.0f}), pane);
  const TraceScene one(asset, TraceScene::instance_parts(asset));
  // A sky of one colour: every path escapes through the pane (bounces 0: no floor light).
  StaticLights sky;
  sky.sky.enabled = true;
  sky.sky.zenith = sky.sky.horizon = sky.sky.ground = glm::vec3(1.0f);
  sky.sky.sun_disc = 0.0f;
  jobs::JobScheduler jobs(workers(2));
  LightmapSettings settings;
  settings.samples = 64;
  settings.bounces = 0;
  settings.parts = {0};
  const Lightmap map = bake_lightmap(jobs, one, sky, settings);
  uint32_t n = 0;
  for_each_texel(map, one, 0, [&](glm::vec3, glm::vec4 texel) {
    EXPECT_NEAR(texel.r, 0.7f, 2e-3f);
    n += 1;
  });
  EXPECT_GT(n, 100u);

  render::add_box(asset, {100.0f, 0.01f, 100.0f}, glm::translate(glm::mat4(1.0f), {0.0f, 0.8f, 0.0f}), pane);
  const TraceScene two(asset, TraceScene::instance_parts(asset));
  const glm::vec3 o = TraceScene::offset_origin(glm::vec3(0.0f), {0, 1, 0});
  EXPECT_NEAR(two.transmittance({o, {0.0f, 2.0f, 0.0f}, 0.0f, 1.0f}).g, 0.49f, 1e-5f);
  // A ray through the edge the pane's two top triangles share counts the pane once.
  EXPECT_NEAR(one.transmittance({o, {0.0f, 2.0f, 0.0f}, 0.0f, 1.0f}).g, 0.7f, 1e-5f);
}

}  // namespace
}  // namespace halogen::bake
