// Stability, the accumulation and the packed channels (docs/STABILITY.md "Specular power",
// "Accumulation saturation"):
//   - the specular power's log2 / 10.5 UNORM8 encoding over [1, 2048]: the relative error per
//     step, and what the clamp above 2^10.5 costs;
//   - RT0's intensity channel (irradiance luminance / 2 in 8 bits): its relative error;
//   - 1 to 32 lights overlapping one white spot, their sum passing the talk's [0..2] range: the
//     RGBA8 accumulation must clamp per channel to exactly min(sum, 2) (no wrap, no flash), its
//     intensity channel likewise, while the reference precision keeps the sum.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen {
namespace {

using testing::VulkanTest;

float unorm8(float x) { return std::round(std::clamp(x, 0.0f, 1.0f) * 255.0f) / 255.0f; }

TEST(StabilityPacking, SpecularPowerRelativeErrorPerStepAndAtTheClamp) {
  double worst_in_range = 0.0, worst_clamped = 0.0;
  for (double p = 1.0; p <= 2048.0; p *= 1.001) {
    const float stored = unorm8(encoding::encode_spec_power(float(p)));
    const double e = std::abs(encoding::decode_spec_power(stored) - p) / p;
    double& worst = p <= encoding::kMaxSpecPower ? worst_in_range : worst_clamped;
    worst = std::max(worst, e);
  }
  const double step = std::exp2(encoding::kSpecPowerLog2Scale / 255.0) - 1.0;
  std::printf("spec power: one step %.4f relative; worst round trip %.4f in [1, %.0f], %.4f clamped up to 2048\n", step,
              worst_in_range, encoding::kMaxSpecPower, worst_clamped);
  EXPECT_LE(worst_in_range, 0.5 * step + 1e-4);  // half a step: the encoding is uniform in log2
  EXPECT_NEAR(worst_clamped, 1.0 - encoding::kMaxSpecPower / 2048.0, 1e-3);  // 29 % at 2048
}

TEST(StabilityPacking, IntensityChannelRelativeError) {
  std::printf("intensity (irradiance luminance) stored in RT0 alpha, 8 bits over [0, 2]:\n");
  double previous = 1e9;
  for (float irradiance : {0.01f, 0.05f, 0.1f, 0.5f, 1.0f, 2.0f}) {
    double worst = 0.0;
    const float lo = irradiance * 0.9f, hi = std::min(irradiance * 1.1f, encoding::kAccumulationRange);
    for (float x = lo; x <= hi; x += irradiance * 0.001f) {
      const glm::vec4 e = encoding::encode_accumulation(glm::vec3(0.0f), glm::vec3(x));
      worst = std::max(worst, std::abs(double(encoding::decode_intensity(unorm8(e.w))) - x) / x);
    }
    std::printf("  irradiance %.2f: relative error up to %.4f\n", irradiance, worst);
    EXPECT_LE(worst, (1.0 / 255.0) / lo + 1e-4) << irradiance;  // half a step of 2 / 255
    EXPECT_LT(worst, previous);
    previous = worst;
  }
}

// One white floor under n equal lights at one point, read back at the centre pixel.
struct Spot {
  float talk[4];       // RT0 decoded: light rgb, intensity
  float reference[4];  // the same from the reference precision (unclamped)
};

Spot lit_by(render::DeferredRenderer& talk, render::DeferredRenderer& reference, int n) {
  render::SceneAsset asset;
  render::MaterialAsset white;
  white.base_color = glm::vec4(1.0f);
  white.roughness = 1.0f;
  render::add_plane(asset, 20.0f, glm::mat4(1.0f), render::add_material(asset, white));
  const auto talk_scene = talk.upload(asset);
  const auto ref_scene = reference.upload(asset);
  render::FrameDescription f;
  f.view = render::make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 4.0f, 0.01f), glm::vec3(0.0f), glm::vec3(0, 1, 0))),
                             1.0f, 16.0f / 9.0f, 0.1f, 50.0f);
  talk_scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
  for (int i = 0; i < n; ++i) {
    render::LocalLight l;
    l.position = {0.0f, 0.5f, 0.0f};
    l.radius = 3.0f;
    l.color = {1.0f, 0.5f, 0.25f};  // orange: red saturates first
    l.intensity = 0.6f;
    f.lights.push_back(l);
  }
  talk.render(f, *talk_scene);
  reference.render(f, *ref_scene);
  const render::HostImage t = talk.read_gbuffer(0), r = reference.read_gbuffer(0);
  const std::size_t centre = std::size_t(t.height / 2) * t.width + t.width / 2;
  Spot s{};
  for (int c = 0; c < 4; ++c) {
    const float v = float(uint8_t(t.pixels[centre * 4 + c])) / 255.0f;
    // RGB is sRGB-encoded in the target; alpha is linear.
    const float linear = c < 3 ? (v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f)) : v;
    s.talk[c] = linear * encoding::kAccumulationRange;
    uint16_t half = 0;
    std::memcpy(&half, &r.pixels[centre * 8 + c * 2], sizeof half);
    s.reference[c] = glm::unpackHalf1x16(half);
  }
  return s;
}

TEST_F(VulkanTest, AccumulationSaturatesGracefullyPerChannel) {
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer talk(context(), cache, {160, 90});
  render::RendererDesc ref_desc{160, 90};
  ref_desc.precision = render::GBufferPrecision::reference;
  render::DeferredRenderer reference(context(), cache, ref_desc);
  std::printf("lights  reference r g b intensity        talk r g b intensity\n");
  float last_talk[4] = {0, 0, 0, 0};
  for (int n : {1, 2, 4, 8, 16, 32}) {
    const Spot s = lit_by(talk, reference, n);
    std::printf("  %3d   %6.3f %6.3f %6.3f %6.3f      %6.3f %6.3f %6.3f %6.3f\n", n, s.reference[0], s.reference[1],
                s.reference[2], s.reference[3], s.talk[0], s.talk[1], s.talk[2], s.talk[3]);
    for (int c = 0; c < 4; ++c) {
      // The talk's value is the reference's clamped to [0, 2]: 8-bit sRGB rounding per light
      // blend is the only other difference (measured: 3.3 % after 32 blends, blue at 1.72).
      const float expected = std::min(s.reference[c], encoding::kAccumulationRange);
      EXPECT_NEAR(s.talk[c], expected, 0.01f + 0.04f * expected) << n << " lights, channel " << c;
      if (s.reference[c] > 1.05f * encoding::kAccumulationRange) {  // saturated: exactly the top
        EXPECT_GE(s.talk[c], 0.995f * encoding::kAccumulationRange) << n << " lights, channel " << c;
      }
      EXPECT_GE(s.talk[c], last_talk[c] - 1e-3f) << "more light made channel " << c << " darker";
      EXPECT_TRUE(std::isfinite(s.reference[c]));
      last_talk[c] = s.talk[c];
    }
  }
  EXPECT_GT(last_talk[0], 1.99f) << "32 lights did not saturate red";
}

}  // namespace
}  // namespace halogen
