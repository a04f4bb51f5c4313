// Lightmaps and sun occlusion (bake/lightmap.h): the chart layout of a box, a box's sun shadow
// on the floor against the analytic one, a point light's texels against the exact irradiance,
// the same pages for 1 and 2 workers.
#include <cmath>
#include <cstring>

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

// Calls fn(world position, texel) for every covered texel of `part`.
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
          if (u < 0.001f || v < 0.001f || u + v > 0.999f) continue;  // strictly inside this triangle
          fn((1.0f - u - v) * p[0] + u * p[1] + v * p[2], map.texel(chart.page, x, y));
        }
    }
}

TEST(Lightmap, ABoxGetsSixChartsThatDoNotOverlap) {
  render::SceneAsset asset;
  render::add_box(asset, {1.0f, 0.5f, 2.0f}, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  LightmapSettings settings;
  const LightmapLayout layout = layout_lightmap(scene, settings);
  ASSERT_EQ(layout.charts.size(), 6u);
  EXPECT_EQ(layout.pages, 1u);
  for (std::size_t i = 0; i < layout.charts.size(); ++i) {
    const Chart& a = layout.charts[i];
    EXPECT_EQ(a.triangle_count, 2u);
    EXPECT_LE(a.origin.x + a.size.x, layout.page_size);
    for (std::size_t j = i + 1; j < layout.charts.size(); ++j) {
      const Chart& b = layout.charts[j];
      const bool apart = a.origin.x + a.size.x <= b.origin.x || b.origin.x + b.size.x <= a.origin.x ||
                         a.origin.y + a.size.y <= b.origin.y || b.origin.y + b.size.y <= a.origin.y;
      EXPECT_TRUE(apart) << "charts " << i << " and " << j << " overlap";
    }
    for (uint32_t t = a.first_triangle; t < a.first_triangle + a.triangle_count; ++t)
      for (const glm::vec2& uv : layout.triangles[t].uv) {
        EXPECT_GE(uv.x, float(a.origin.x + settings.padding));
        EXPECT_LE(uv.y, float(a.origin.y + a.size.y - settings.padding));
      }
  }
  // The 2 x 4 m top face at 4 texels per metre: 8 x 16 texels of surface.
  const auto big = std::max_element(layout.charts.begin(), layout.charts.end(),
                                    [](const Chart& a, const Chart& b) { return a.size.x * a.size.y < b.size.x * b.size.y; });
  EXPECT_EQ(big->size.x * big->size.y, (8u + 2 * settings.padding + 1) * (16u + 2 * settings.padding + 1));
}

// A floor and a 1 x 2 x 1 m box under a sun.
struct SunScene {
  render::SceneAsset asset;
  StaticLights lights;
  glm::vec3 box_min{-0.5f, 0.0f, -0.5f}, box_max{0.5f, 2.0f, 0.5f};
  SunScene() {
    const uint32_t grey = render::add_material(asset, matte(glm::vec3(0.5f)));
    render::add_plane(asset, 8.0f, glm::mat4(1.0f), grey);
    render::add_box(asset, {0.5f, 1.0f, 0.5f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.0f, 0.0f}), grey);
    render::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.6f, -1.0f, 0.3f));
    lights.suns.push_back(sun);
  }
  // Whether the ray from p towards the sun meets the box grown by `grow` on every side.
  bool shadowed(glm::vec3 p, float grow) const {
    const glm::vec3 d = -lights.suns[0].direction;
    float t0 = 0.0f, t1 = 1e9f;
    for (int a = 0; a < 3; ++a) {
      const float lo = (box_min[a] - grow - p[a]) / d[a], hi = (box_max[a] + grow - p[a]) / d[a];
      t0 = std::max(t0, std::min(lo, hi));
      t1 = std::min(t1, std::max(lo, hi));
    }
    return t0 <= t1;
  }
};

TEST(Lightmap, TheFloorsSunOcclusionFollowsTheBoxsAnalyticShadow) {
  const SunScene s;
  const TraceScene scene(s.asset, TraceScene::instance_parts(s.asset));
  jobs::JobScheduler jobs(workers(2));
  LightmapSettings settings;
  settings.samples = 0;
  settings.texels_per_metre = 8.0f;
  const Lightmap map = bake_lightmap(jobs, scene, s.lights, settings);
  ASSERT_TRUE(map.complete);
  uint32_t dark = 0, lit = 0;
  for_each_texel(map, scene, 0, [&](glm::vec3 p, glm::vec4 texel) {
    if (std::abs(p.x) < 0.6f && std::abs(p.z) < 0.6f) return;  // under the box
    if (s.shadowed(p, -0.05f)) {
      EXPECT_EQ(texel.a, 0.0f) << "lit inside the shadow at " << p.x << ", " << p.z;
      dark += 1;
    } else if (!s.shadowed(p, 0.05f)) {
      EXPECT_EQ(texel.a, 1.0f) << "shadowed outside it at " << p.x << ", " << p.z;
      lit += 1;
    }
  });
  EXPECT_GT(dark, 50u);
  EXPECT_GT(lit, 1000u);
  std::printf("sun occlusion: %u texels in the shadow, %u outside, %.2f s\n", dark, lit, map.seconds);
}

TEST(Lightmap, APointLightsTexelsHoldTheExactIrradiance) {
  render::SceneAsset asset;
  render::add_plane(asset, 4.0f, glm::mat4(1.0f), render::add_material(asset, matte(glm::vec3(0.5f))));
  StaticLights lights;
  render::LocalLight l;
  l.position = {0.3f, 1.0f, -0.4f};
  l.radius = 3.0f;
  l.intensity = 2.0f;
  lights.lights.push_back(l);
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  jobs::JobScheduler jobs(workers(2));
  LightmapSettings settings;
  settings.samples = 0;  // no sky, no bounce: the direct light alone
  const Lightmap map = bake_lightmap(jobs, scene, lights, settings);
  uint32_t n = 0;
  for_each_texel(map, scene, 0, [&](glm::vec3 p, glm::vec4 texel) {
    const glm::vec3 to = l.position - p;
    const float d = glm::length(to), f = std::max(0.0f, 1.0f - d * d / (l.radius * l.radius));
    EXPECT_NEAR(texel.r, l.intensity * f * f * to.y / d, 1e-4f) << p.x << ", " << p.z;
    EXPECT_EQ(texel.a, 1.0f) << "no sun: nothing occludes it";
    n += 1;
  });
  EXPECT_GT(n, 200u);
}

TEST(Lightmap, ThePagesAreTheSameBitForBitWithOneOrTwoWorkers) {
  SunScene s;
  s.lights.sky.enabled = true;
  render::LocalLight l;
  l.position = {1.0f, 1.0f, 1.0f};
  l.radius = 4.0f;
  s.lights.lights.push_back(l);
  const TraceScene scene(s.asset, TraceScene::instance_parts(s.asset));
  LightmapSettings settings;
  settings.samples = 8;
  settings.sun_samples = 4;
  settings.texels_per_metre = 2.0f;
  auto bake = [&](uint32_t threads) {
    jobs::JobScheduler jobs(workers(threads));
    return bake_lightmap(jobs, scene, s.lights, settings);
  };
  const Lightmap one = bake(1), two = bake(2);
  ASSERT_EQ(one.pages.size(), two.pages.size());
  for (std::size_t p = 0; p < one.pages.size(); ++p) EXPECT_EQ(one.pages[p].pixels, two.pages[p].pixels) << "page " << p;
  EXPECT_EQ(one.rays, two.rays);
}

}  // namespace
}  // namespace halogen::bake

namespace halogen::bake {
namespace {

// A 4 x 4 m floor whose TEXCOORD_1 maps it into the left half of the UV square (mirrored in v).
render::SceneAsset lightmapped_floor(glm::vec2 scale = {0.5f, 1.0f}) {
  render::SceneAsset asset;
  render::add_plane(asset, 4.0f, glm::mat4(1.0f), render::add_material(asset, testing::matte(glm::vec3(0.5f))));
  render::PrimitiveAsset& p = asset.meshes[0].primitives[0];
  for (uint32_t v = 0; v < p.vertex_count; ++v) {
    const glm::vec3 x = asset.vertices[p.vertex_offset + v].position;
    p.uv1.push_back(glm::vec2((x.x + 2.0f) / 4.0f, 1.0f - (x.z + 2.0f) / 4.0f) * scale);
  }
  return asset;
}

TEST(Lightmap, APartWithTexCoord1IsOneChartLaidOutByThoseUvs) {
  const render::SceneAsset asset = lightmapped_floor();
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  LightmapSettings settings;
  const LightmapLayout layout = layout_lightmap(scene, settings);
  EXPECT_TRUE(layout.warnings.empty());
  ASSERT_EQ(layout.charts.size(), 1u);
  ASSERT_EQ(layout.charts[0].triangle_count, 2u);
  // 16 m2 over half the UV square: sqrt(32) m per UV unit, 4 texels per metre.
  const float side = std::sqrt(32.0f) * settings.texels_per_metre;
  EXPECT_EQ(layout.charts[0].size.x, uint32_t(std::ceil(side)) + 2 * settings.padding + 1);
  const render::PrimitiveAsset& p = asset.meshes[0].primitives[0];
  for (uint32_t t = 0; t < 2; ++t) {
    const ChartTriangle& ct = layout.triangles[t];
    const auto idx = scene.triangle_indices(0, ct.triangle);
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 want = glm::vec2(layout.charts[0].origin) + p.uv1[idx[k]] * side + glm::vec2(float(settings.padding) + 0.5f);
      EXPECT_NEAR(ct.uv[k].x, want.x, 1e-4f);
      EXPECT_NEAR(ct.uv[k].y, want.y, 1e-4f);
    }
  }
  // Baked through those UVs, a point light's texels hold the exact irradiance.
  StaticLights lights;
  render::LocalLight l;
  l.position = {0.3f, 1.0f, -0.4f};
  l.radius = 3.0f;
  lights.lights.push_back(l);
  jobs::JobScheduler jobs(workers(2));
  settings.samples = 0;
  const Lightmap map = bake_lightmap(jobs, scene, lights, settings);
  uint32_t n = 0;
  for_each_texel(map, scene, 0, [&](glm::vec3 q, glm::vec4 texel) {
    const glm::vec3 to = l.position - q;
    const float d = glm::length(to), f = std::max(0.0f, 1.0f - d * d / (l.radius * l.radius));
    EXPECT_NEAR(texel.r, l.intensity * f * f * to.y / d, 1e-4f) << q.x << ", " << q.z;
    n += 1;
  });
  EXPECT_GT(n, 200u);
}

TEST(Lightmap, TexCoord1OutsideTheUnitSquareFallsBackToChartsOfOurOwnWithAWarning) {
  const render::SceneAsset asset = lightmapped_floor({2.0f, 1.0f});
  const TraceScene scene(asset, TraceScene::instance_parts(asset));
  const LightmapLayout layout = layout_lightmap(scene, LightmapSettings{});
  ASSERT_EQ(layout.warnings.size(), 1u);
  EXPECT_NE(layout.warnings[0].find("part 0's TEXCOORD_1 leaves [0, 1] (2, "), std::string::npos) << layout.warnings[0];
  ASSERT_EQ(layout.charts.size(), 1u) << "the floor's own planar chart";
  EXPECT_EQ(layout.charts[0].size.x, 16u + 2 * 2 + 1);
}

}  // namespace
}  // namespace halogen::bake
