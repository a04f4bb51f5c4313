// Stability, depth range (docs/STABILITY.md "Depth range"). The position every light pass
// rebuilds from the depth buffer, against the true position, over the view's whole depth range,
// for near/far ratios 1:100 to 1:1e6:
//   - the talk's D24 (standard Z, the world in stored [kWeaponDepthEnd, 1], 24-bit UNORM);
//   - the reference mode's D32F with reversed Z (the world in stored [0, 1 - kWeaponDepthEnd]).
// Both through the shaders' own arithmetic (gbuffer_encoding.h) in float. Reported: the
// relative error at the far plane, and the distance (as a fraction of far) beyond which the
// error passes 0.1 % of the distance (a 1 cm error at 10 m: where lighting from a rebuilt
// position starts to shift visibly, and where the light volumes' stencil test and the
// shadow-map lookups start to misplace pixels by more than their bias covers).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "halogen/render/frame.h"
#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen {
namespace {

using glm::vec2;
using glm::vec3;
using glm::vec4;

constexpr float kNear = 0.05f;
constexpr double kAdequate = 1e-3;  // relative position error

struct Curve {
  double far_error = 0.0;      // relative, at the far plane
  double adequate_until = 0.0;  // fraction of far where the error first exceeds kAdequate (1: never)
};

// The rebuilt position's relative error along one eye ray, log-spaced from near to far.
template <typename Store>
Curve measure(float far, const glm::mat4& proj, Store store_and_rebuild) {
  Curve c;
  c.adequate_until = 1.0;
  const vec2 uv(0.3f, 0.7f);
  const glm::mat4 inv = glm::inverse(proj);
  const vec3 ray = encoding::view_position_from_depth(inv, uv, 0.5f);  // any depth: the ray's direction
  const int steps = 400;
  for (int i = 0; i <= steps; ++i) {
    const double d = kNear * std::pow(double(far) / kNear, double(i) / steps);  // view distance along -z
    const vec3 p = ray * float(d / -ray.z);
    const vec3 q = store_and_rebuild(p, uv);
    const double e = glm::length(q - p) / d;
    if (e > kAdequate && c.adequate_until == 1.0) c.adequate_until = d / far;
    if (i == steps) c.far_error = e;
  }
  return c;
}

Curve d24_standard(float far) {
  const glm::mat4 proj = render::perspective(1.0f, 16.0f / 9.0f, kNear, far);
  const glm::mat4 inv = glm::inverse(proj);
  return measure(far, proj, [&](vec3 p, vec2 uv) {
    const vec4 clip = proj * vec4(p, 1.0f);
    const double stored = encoding::kWeaponDepthEnd + double(clip.z / clip.w) * (1.0 - encoding::kWeaponDepthEnd);
    const double unorm24 = std::round(stored * 16777215.0) / 16777215.0;
    return encoding::view_position_from_depth(inv, uv, encoding::world_depth_from_stored(float(unorm24)));
  });
}

Curve d32_reversed(float far) {
  const glm::mat4 proj = render::reversed_z_projection(render::perspective(1.0f, 16.0f / 9.0f, kNear, far));
  const glm::mat4 inv = glm::inverse(proj);
  return measure(far, proj, [&](vec3 p, vec2 uv) {
    const vec4 clip = proj * vec4(p, 1.0f);
    const float stored = (clip.z / clip.w) * (1.0f - encoding::kWeaponDepthEnd);
    return encoding::view_position_from_depth(inv, uv, encoding::world_depth_from_stored_reference(stored));
  });
}

TEST(StabilityDepth, RebuiltPositionErrorOverTheDepthRange) {
  std::printf("near %.2f  far      D24 standard: error at far, adequate to   D32F reversed: error at far, adequate to\n",
              kNear);
  std::vector<Curve> d24, d32;
  for (double ratio : {1e2, 1e3, 4e3, 1e4, 1e5, 1e6}) {  // 4e3: the sandbox level (0.05 to 200 m)
    const float far = float(kNear * ratio);
    d24.push_back(d24_standard(far));
    d32.push_back(d32_reversed(far));
    std::printf("1:%-8.1e %9.1f  %12.2e  %6.4f of far            %12.2e  %6.4f of far\n", ratio, far, d24.back().far_error,
                d24.back().adequate_until, d32.back().far_error, d32.back().adequate_until);
  }
  // Measured: D24 stays within 0.1 % to the far plane up to 1:4e3 (1.8e-4 at far); at 1:1e4 it
  // passes 0.1 % at 0.89 of far, at 1:1e5 at 0.069 (0.9 % at far), at 1:1e6 at 0.012 (5.3 % at
  // far). Reversed D32F stays under 1e-7 at every ratio.
  EXPECT_EQ(d24[0].adequate_until, 1.0);  // 1:100
  EXPECT_EQ(d24[1].adequate_until, 1.0);  // 1:1000
  EXPECT_EQ(d24[2].adequate_until, 1.0);  // 1:4000, the sandbox level's camera
  EXPECT_LT(d24[3].adequate_until, 1.0);  // 1:1e4: no longer
  EXPECT_GT(d24[5].far_error, 1e-2);      // 1:1e6: percents
  for (const Curve& c : d32) {
    EXPECT_EQ(c.adequate_until, 1.0);
    EXPECT_LT(c.far_error, 1e-5);
  }
}

}  // namespace
}  // namespace halogen
