// Image-based lighting on the CPU (issue 21, ctest label `ibl`): the SH rotation against a
// brute-force rotation of sampled directions, the 8x8 map's encoding round trip and its error
// against the SH it encodes, the probe index against a scan, and the blend's continuity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/ibl.h"
#include "halogen/render/sh.h"

using namespace halogen::render;

namespace {

// A light environment with some of everything: a constant, two coloured directional sources
// and a dimmer third, so every band carries something in every channel.
Sh9 test_environment() {
  Sh9 sh = sh_constant(glm::vec3(0.05f, 0.06f, 0.08f));
  sh_add_directional(sh, glm::normalize(glm::vec3(0.3f, 0.9f, 0.2f)), glm::vec3(0.8f, 0.5f, 0.2f));
  sh_add_directional(sh, glm::normalize(glm::vec3(-0.7f, -0.2f, 0.6f)), glm::vec3(0.1f, 0.3f, 0.7f));
  sh_add_directional(sh, glm::normalize(glm::vec3(0.1f, -0.8f, -0.5f)), glm::vec3(0.2f, 0.25f, 0.1f));
  return sh;
}

glm::vec3 evaluate(const Sh9& sh, const glm::vec3& d) {
  const auto y = sh_basis(d);
  glm::vec3 v(0.0f);
  for (int i = 0; i < kShCoefficients; ++i) v += sh.c[i] * y[i];
  return v;
}

glm::mat3 test_rotation() {
  return glm::mat3(glm::rotate(glm::mat4(1.0f), 1.1f, glm::normalize(glm::vec3(0.4f, -0.7f, 0.6f))));
}

}  // namespace

TEST(ShRotation, MatchesProjectingTheEnvironmentSampledThroughTheTurnedDirections) {
  // Brute force: project g(d) = f(R^T d) onto the basis by quadrature over a fine latitude-
  // longitude grid (solid-angle weights), then compare with sh_rotate's closed form.
  const Sh9 f = test_environment();
  const glm::mat3 r = test_rotation();
  Sh9 brute;
  const int rows = 256, cols = 512;
  for (int i = 0; i < rows; ++i) {
    const double theta = (i + 0.5) * std::numbers::pi / rows;
    for (int j = 0; j < cols; ++j) {
      const double phi = (j + 0.5) * 2.0 * std::numbers::pi / cols;
      const glm::vec3 d(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                        float(std::cos(theta)));
      const float weight = float(std::sin(theta) * (std::numbers::pi / rows) * (2.0 * std::numbers::pi / cols));
      sh_add(brute, d, evaluate(f, glm::transpose(r) * d), weight);
    }
  }
  const Sh9 turned = sh_rotate(f, r);
  for (int i = 0; i < kShCoefficients; ++i)
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(turned.c[i][ch], brute.c[i][ch], 2e-4f) << "coefficient " << i << " channel " << ch;
}

TEST(ShRotation, TheTurnedLightAtATurnedDirectionIsTheOriginalsAndTheIdentityChangesNothing) {
  const Sh9 f = test_environment();
  const glm::mat3 r = test_rotation();
  const Sh9 turned = sh_rotate(f, r);
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  for (int k = 0; k < 100; ++k) {
    const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 a = sh_cosine_mean(turned, r * d), b = sh_cosine_mean(f, d);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], b[ch], 1e-5f);
  }
  const Sh9 same = sh_rotate(f, glm::mat3(1.0f));
  for (int i = 0; i < kShCoefficients; ++i)
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(same.c[i][ch], f.c[i][ch], 1e-6f);
  // Turning there and back is the identity.
  const Sh9 back = sh_rotate(turned, glm::transpose(r));
  for (int i = 0; i < kShCoefficients; ++i)
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(back.c[i][ch], f.c[i][ch], 1e-5f);
}

TEST(IblMap, EachTexelHoldsTheCosineMeanAtItsCentreWithinOneSrgbStep) {
  const Sh9 sh = test_environment();
  const IblMap map = encode_ibl_map(sh);
  for (uint32_t y = 0; y < kIblMapSize; ++y)
    for (uint32_t x = 0; x < kIblMapSize; ++x) {
      const glm::vec3 d = ibl_map_direction(x, y);
      // The lookup at a texel centre is that texel alone.
      const glm::vec3 read = sample_ibl_map(map, d);
      const glm::vec3 exact = glm::clamp(sh_cosine_mean(sh, d), glm::vec3(0.0f), glm::vec3(kIblRange));
      for (int ch = 0; ch < 3; ++ch) {
        // One sRGB step at value v is at most v * 0.03 + 2 / (255 * 12.92) (the linear toe), halved range.
        const float step = kIblRange * (exact[ch] / kIblRange * 0.03f + 1.0f / (255.0f * 12.92f));
        EXPECT_NEAR(read[ch], exact[ch], step) << "texel " << x << ", " << y << " channel " << ch;
      }
    }
}

TEST(IblMap, LookupsForNormalsFacingTheCameraStayWithinTenPercentWorstAndTwoAndAHalfRmsOfTheExactSh) {
  // The 8x8 map's own error (bilinear between 64 directions, 8-bit): what the talk's map costs
  // against evaluating the nine coefficients per pixel. Normals with view z >= 0. Measured:
  // worst 7.4 %, RMS 1.9 % of the brightest value (a hemi-octahedral map: 9.6 % and 1.4 %).
  const Sh9 sh = test_environment();
  const IblMap map = encode_ibl_map(sh);
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  float worst = 0.0f, peak = 0.0f;
  double squares = 0.0;
  const int samples = 2000;
  for (int k = 0; k < samples; ++k) {
    glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    n.z = std::abs(n.z);
    const glm::vec3 exact = glm::max(sh_cosine_mean(sh, n), glm::vec3(0.0f));
    peak = std::max(peak, std::max({exact.r, exact.g, exact.b}));
    const glm::vec3 e = glm::abs(sample_ibl_map(map, n) - exact);
    worst = std::max(worst, std::max({e.r, e.g, e.b}));
    squares += glm::dot(e, e);
  }
  EXPECT_LT(worst, 0.10f * peak) << "worst " << worst << " of peak " << peak;
  EXPECT_LT(std::sqrt(squares / (3.0 * samples)), 0.025 * peak);
}

TEST(ProbeIndex, FindsTheSameNearestProbesAsAScanTiesToTheLowerIndex) {
  std::vector<ProbeSite> sites;
  // A grid (many exact ties) and random points.
  for (int x = 0; x < 8; ++x)
    for (int z = 0; z < 6; ++z) sites.push_back({glm::dvec3(2.0 * x, 1.5, 2.0 * z), 4.0f});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 18.0);
  for (int i = 0; i < 150; ++i) sites.push_back({glm::dvec3(u(rng), u(rng) * 0.2, u(rng)), 3.0f});
  ProbeIndex index;
  index.build(sites);
  for (int q = 0; q < 500; ++q) {
    // Every fifth query at a grid point's midpoint: four probes at one distance.
    const glm::dvec3 p = q % 5 == 0 ? glm::dvec3(2.0 * (q % 7) + 1.0, 1.5, 2.0 * (q % 5) + 1.0) : glm::dvec3(u(rng), u(rng) * 0.2, u(rng));
    std::vector<ProbeHit> scan;
    for (uint32_t i = 0; i < sites.size(); ++i) scan.push_back({i, glm::distance(p, sites[i].position)});
    std::sort(scan.begin(), scan.end(), [&](const ProbeHit& a, const ProbeHit& b) {
      const double da = glm::dot(p - sites[a.probe].position, p - sites[a.probe].position);
      const double db = glm::dot(p - sites[b.probe].position, p - sites[b.probe].position);
      return da < db || (da == db && a.probe < b.probe);
    });
    ProbeHit hits[5];
    ASSERT_EQ(index.nearest(p, 5, hits), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(hits[k].probe, scan[k].probe) << "query " << q << " rank " << k;
  }
  ProbeIndex empty;
  empty.build({});
  ProbeHit none[4];
  EXPECT_EQ(empty.nearest(glm::dvec3(0.0), 4, none), 0u);
}

TEST(ProbeBlend, WeightsSumToOneAndChangeContinuouslyAsAPointCrossesAGrid) {
  std::vector<ProbeSite> sites;
  for (int x = 0; x < 6; ++x)
    for (int z = 0; z < 6; ++z) sites.push_back({glm::dvec3(2.0 * x, 1.0, 2.0 * z), 4.0f});
  ProbeIndex index;
  index.build(sites);
  // A value per probe; the blend of those values along a diagonal walk in 1 mm steps.
  auto value = [](uint32_t probe) { return double(probe % 7); };
  double previous = -1.0, worst_step = 0.0;
  for (int s = 0; s <= 10000; ++s) {
    const glm::dvec3 p(0.3 + s * 0.001, 1.2, 0.1 + s * 0.0008);
    ProbeHit hits[kIblProbes + 1];
    const uint32_t n = index.nearest(p, kIblProbes + 1, hits);
    const ProbeBlend b = blend_probes(std::span(hits, n), index);
    double sum = b.ambient, v = 0.0;
    for (uint32_t i = 0; i < b.count; ++i) sum += b.weight[i], v += b.weight[i] * value(b.probe[i]);
    ASSERT_NEAR(sum, 1.0, 1e-5);
    if (previous >= 0.0) worst_step = std::max(worst_step, std::abs(v - previous));
    previous = v;
  }
  // Values differ by up to 6 between neighbours 2 m apart: a step over 1 mm stays far below one.
  EXPECT_LT(worst_step, 0.05) << "the blend jumped by " << worst_step << " over 1 mm";
}

TEST(ProbeBlend, FarFromEveryProbeTheAmbientTermTakesOver) {
  std::vector<ProbeSite> sites{{glm::dvec3(0.0), 2.0f}, {glm::dvec3(1.0, 0.0, 0.0), 2.0f}};
  ProbeIndex index;
  index.build(sites);
  ProbeHit hits[kIblProbes + 1];
  const uint32_t n = index.nearest(glm::dvec3(10.0, 0.0, 0.0), kIblProbes + 1, hits);
  const ProbeBlend b = blend_probes(std::span(hits, n), index);
  EXPECT_FLOAT_EQ(b.ambient, 1.0f);
  const uint32_t m = index.nearest(glm::dvec3(0.1, 0.0, 0.0), kIblProbes + 1, hits);
  const ProbeBlend c = blend_probes(std::span(hits, m), index);
  EXPECT_LT(c.ambient, 0.01f);
  EXPECT_GT(c.weight[0], c.weight[1]);  // the nearer probe counts more
}
