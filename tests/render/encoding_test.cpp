// The G-buffer encodings (render/include/halogen/render/shared/gbuffer_encoding.h), checked on
// the same source the shaders compile.
#include <cmath>

#include <gtest/gtest.h>

#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::encoding {
namespace {

TEST(Encoding, SpecPowerRoundTripsWithinOneUnorm8StepOverItsRange) {
  // One UNORM8 step of log2(p)/10.5 is a factor 2^(10.5/255) = 1.0289 in power.
  const float step = std::exp2(kSpecPowerLog2Scale / 255.0f) - 1.0f;
  float worst = 0.0f;
  for (float p = 1.0f; p <= kMaxSpecPower; p *= 1.01f) {
    const float stored = std::round(encode_spec_power(p) * 255.0f) / 255.0f;
    worst = std::max(worst, std::abs(decode_spec_power(stored) - p) / p);
  }
  EXPECT_LE(worst, 0.5f * step + 1e-4f);
  EXPECT_FLOAT_EQ(encode_spec_power(4096.0f), 1.0f);  // beyond the range: clamped, not wrapped
  EXPECT_FLOAT_EQ(encode_spec_power(0.0f), 0.0f);
}

TEST(Encoding, NormalRoundTripsForCameraFacingNormals) {
  float worst = 0.0f;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const float theta = 1.5f * float(i) / 63.0f;  // up to 86 degrees from the view axis
      const float phi = 6.2831853f * float(j) / 64.0f;
      const vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const vec3 d = decode_normal(encode_normal(n));
      worst = std::max(worst, std::acos(std::min(1.0f, dot(n, d))));
    }
  EXPECT_LT(worst, 1e-3f);
}

TEST(Encoding, AccumulationRangeIsZeroToTwoWithIntensityInAlpha) {
  const vec4 e = encode_accumulation(vec3(1.0f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(e.x, 0.5f);
  EXPECT_NEAR(e.w, luminance(vec3(1.0f, 0.5f, 0.25f)) / 2.0f, 1e-6f);
  const vec4 sat = encode_accumulation(vec3(5.0f));
  EXPECT_FLOAT_EQ(sat.x, 1.0f);
  EXPECT_FLOAT_EQ(sat.w, 1.0f);
  EXPECT_FLOAT_EQ(decode_accumulation(e).y, 0.5f);
}

TEST(Encoding, MaterialConversionKeepsDielectricsDiffuseAndMetalsSpecular) {
  EXPECT_FLOAT_EQ(material_spec_intensity(vec3(0.8f), 0.0f), 0.04f);
  EXPECT_FLOAT_EQ(material_spec_intensity(vec3(0.9f, 0.6f, 0.2f), 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(material_albedo(vec3(0.9f), 1.0f).x, 0.0f);
  EXPECT_GT(material_spec_power(0.1f), material_spec_power(0.5f));
  EXPECT_FLOAT_EQ(material_spec_power(1.0f), 1.0f);
}

}  // namespace
}  // namespace halogen::encoding
