// Stability, light extremes and non-finite lights (docs/STABILITY.md "Light extremes"). A floor
// and a crate under one ordinary light, then one extreme light added: radius 0 and 1e6,
// intensity 0 and 1e6, spot cones of 0 and 179 degrees, a light lying on the floor, and lights
// with a NaN or infinite field. For each, in both precisions and with the tiled method too:
//   - light only adds: no pixel darker than without the extreme light (a NaN anywhere in the
//     light's arithmetic blends to black, which this catches), and no non-finite value in the
//     reference precision's RGBA16F accumulation;
//   - the lights that should add nothing (radius 0, intensity 0, a 0-degree cone, non-finite)
//     leave the image as it was; the others light something.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "stability_support.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;

constexpr uint32_t kW = 160, kH = 90;

struct Case {
  std::string name;
  LocalLight light;
  bool adds_nothing = false;
  int min_lit = 100;  // pixels it must brighten when it adds something
};

std::vector<Case> cases() {
  LocalLight base;
  base.position = {1.0f, 1.0f, -1.0f};
  base.radius = 4.0f;
  base.intensity = 1.0f;
  std::vector<Case> out;
  auto with = [&](std::string name, auto change, bool nothing) {
    LocalLight l = base;
    change(l);
    out.push_back({std::move(name), l, nothing});
  };
  with("radius 0", [](LocalLight& l) { l.radius = 0.0f; }, true);
  with("radius 1e6", [](LocalLight& l) { l.radius = 1e6f; }, false);
  with("intensity 0", [](LocalLight& l) { l.intensity = 0.0f; }, true);
  with("intensity 1e6", [](LocalLight& l) { l.intensity = 1e6f; }, false);
  with("spot cone 0 degrees", [](LocalLight& l) {
    l.type = LocalLightType::spot;
    l.position = {0.0f, 3.0f, 0.0f};
    l.direction = {0.0f, -1.0f, 0.0f};
    l.inner_angle = l.outer_angle = 0.0f;
  }, true);
  with("spot cone 179 degrees", [](LocalLight& l) {
    l.type = LocalLightType::spot;
    l.position = {0.0f, 1.0f, 0.0f};
    l.direction = {0.0f, -1.0f, 0.0f};
    l.inner_angle = glm::radians(80.0f);
    l.outer_angle = glm::radians(89.5f);  // half-angle: a 179-degree cone
  }, false);
  // In the floor's plane: every floor point sees it at grazing incidence (n.l = 0, exactly
  // unlit, and no NaN from the zero distance under it); only the crate's side is lit.
  with("on the floor", [](LocalLight& l) { l.position = {-1.0f, 0.0f, 0.5f}; }, false);
  out.back().min_lit = 20;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  with("NaN position", [&](LocalLight& l) { l.position.y = nan; }, true);
  with("infinite radius", [&](LocalLight& l) { l.radius = inf; }, true);
  with("NaN colour", [&](LocalLight& l) { l.color.g = nan; }, true);
  with("NaN spot direction", [&](LocalLight& l) {
    l.type = LocalLightType::spot;
    l.direction = glm::vec3(nan);
  }, true);
  return out;
}

struct Scene {
  SceneAsset asset;
  Scene() { stability::add_floor_and_crate(asset, glm::translate(glm::mat4(1.0f), {0.5f, 0.5f, -1.5f})); }
  FrameDescription frame(const GpuScene& scene) const {
    FrameDescription f;
    f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 2.5f, 4.0f), glm::vec3(0.0f, 0.3f, -1.0f), glm::vec3(0, 1, 0))),
                       1.0f, float(kW) / float(kH), 0.1f, 60.0f);
    f.ambient = glm::vec3(0.05f);
    scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
    LocalLight ordinary;
    ordinary.position = {-2.0f, 1.5f, 0.0f};
    ordinary.radius = 5.0f;
    ordinary.intensity = 0.8f;
    f.lights.push_back(ordinary);
    return f;
  }
};

void check_extremes(const Context& ctx, GBufferPrecision precision, LightingMethod method) {
  PipelineCache cache(ctx, "");
  RendererDesc desc{kW, kH};
  desc.precision = precision;
  DeferredRenderer renderer(ctx, cache, desc);
  renderer.settings().lighting = method;
  const Scene s;
  const auto scene = renderer.upload(s.asset);
  const FrameDescription base = s.frame(*scene);
  const uint32_t base_pairs = renderer.render(base, *scene).forward_light_pairs;
  const HostImage before = renderer.read_output();
  for (const Case& c : cases()) {
    FrameDescription f = base;
    f.lights.push_back(c.light);
    const FrameStats stats = renderer.render(f, *scene);
    const HostImage after = renderer.read_output();
    int darker = 0, brighter = 0;
    for (std::size_t i = 0; i < after.pixels.size(); ++i) {
      if (i % 4 == 3) continue;
      const int d = int(uint8_t(after.pixels[i])) - int(uint8_t(before.pixels[i]));
      darker += d < -1 ? 1 : 0;
      brighter += d > 1 ? 1 : 0;
    }
    const int non_finite = precision == GBufferPrecision::reference ? stability::non_finite_texels(renderer) : 0;
    std::printf("%-22s %-9s %-16s darker %5d  brighter %5d  non-finite RT0/RT1 %d  lights not drawn %u\n", c.name.c_str(),
                precision == GBufferPrecision::reference ? "reference" : "talk", lighting_method_name(method), darker,
                brighter, non_finite, stats.lights_non_finite);
    EXPECT_EQ(darker, 0) << c.name;
    EXPECT_EQ(non_finite, 0) << c.name;
    if (c.adds_nothing)
      EXPECT_EQ(brighter, 0) << c.name;
    else
      EXPECT_GT(brighter, c.min_lit) << c.name << " lit nothing";
    const bool finite_light = c.name.find("NaN") == std::string::npos && c.name.find("infinite") == std::string::npos;
    EXPECT_EQ(stats.lights_non_finite, finite_light ? 0u : 1u) << c.name;
    if (!finite_light) {
      EXPECT_EQ(stats.forward_light_pairs, base_pairs) << c.name << ": paired with draws";
    }
  }
}

TEST_F(VulkanTest, ExtremeLightsNeitherDarkenNorPoisonTheTalksPrecision) {
  check_extremes(context(), GBufferPrecision::talk, LightingMethod::stencil_volumes);
}

TEST_F(VulkanTest, ExtremeLightsNeitherDarkenNorPoisonTheReferencePrecision) {
  check_extremes(context(), GBufferPrecision::reference, LightingMethod::stencil_volumes);
}

TEST_F(VulkanTest, ExtremeLightsNeitherDarkenNorPoisonTiledLighting) {
  check_extremes(context(), GBufferPrecision::reference, LightingMethod::tiled);
}

TEST_F(VulkanTest, ExtremeLightsNeitherDarkenNorPoisonForwardLighting) {
  check_extremes(context(), GBufferPrecision::reference, LightingMethod::forward_multi_pass);
}

}  // namespace
}  // namespace halogen::render
