// The G-buffer encodings (render/include/halogen/render/shared/gbuffer_encoding.h), checked on
// the same source the shaders compile.
#include <algorithm>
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

TEST(Encoding, AccumulationRangeIsZeroToTwoWithIrradianceIntensityInAlpha) {
  const vec4 e = encode_accumulation(vec3(1.0f, 0.5f, 0.25f), vec3(0.6f, 0.4f, 0.2f));
  EXPECT_FLOAT_EQ(e.x, 0.5f);
  EXPECT_NEAR(decode_intensity(e.w), luminance(vec3(0.6f, 0.4f, 0.2f)), 1e-6f);
  const vec4 sat = encode_accumulation(vec3(5.0f), vec3(9.0f));
  EXPECT_FLOAT_EQ(sat.x, 1.0f);
  EXPECT_FLOAT_EQ(sat.w, 1.0f);
  EXPECT_FLOAT_EQ(decode_accumulation(e).y, 0.5f);
}

// The decal pass's fixed-function blend, evaluated on the stored (halved) values, is the
// documented formula on the unhalved ones; with grey pre-baked light it equals the decal's
// albedo lit like the surface under it.
TEST(Encoding, DecalBlendOnStoredValuesIsTheIntensityFix) {
  const vec3 ambient(0.2f), surface_albedo(0.7f, 0.6f, 0.5f), decal_albedo(0.1f, 0.3f, 0.05f);
  const float spec = 0.04f, occlusion = 0.8f, a = 0.75f;
  const vec4 stored = encode_accumulation(ambient * (surface_albedo + vec3(spec)) * occlusion, ambient * occlusion);
  const vec3 src = a * decal_prebaked_colour(decal_albedo, spec);
  const vec3 blended = src * stored.w + vec3(stored) * (1.0f - a);  // DST_ALPHA, ONE_MINUS_SRC_ALPHA
  const vec3 expected = decal_fixed_accumulation(decode_accumulation(stored), decode_intensity(stored.w), decal_albedo, spec, a);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(blended[c] * kAccumulationRange, expected[c], 1e-6f);
  const vec3 baked = (1.0f - a) * ambient * (surface_albedo + vec3(spec)) * occlusion +
                     a * ambient * (decal_albedo + vec3(spec)) * occlusion;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(expected[c], baked[c], 1e-6f);
}

TEST(Encoding, DepthRangeSplitMapsBothProjectionsBack) {
  EXPECT_TRUE(is_weapon_depth(0.0f));
  EXPECT_TRUE(is_weapon_depth(0.049f));
  EXPECT_FALSE(is_weapon_depth(kWeaponDepthEnd));
  EXPECT_FLOAT_EQ(world_depth_from_stored(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(world_depth_from_stored(kWeaponDepthEnd), 0.0f);
  EXPECT_NEAR(world_depth_from_stored(kWeaponDepthEnd + 0.5f * (1.0f - kWeaponDepthEnd)), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(weapon_depth_from_stored(kWeaponDepthEnd), 1.0f);
  EXPECT_FLOAT_EQ(weapon_depth_from_stored(0.025f), 0.5f);
}

TEST(Encoding, MaterialConversionKeepsDielectricsDiffuseAndMetalsSpecular) {
  EXPECT_FLOAT_EQ(material_spec_intensity(vec3(0.8f), 0.0f), 0.04f);
  EXPECT_FLOAT_EQ(material_spec_intensity(vec3(0.9f, 0.6f, 0.2f), 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(material_albedo(vec3(0.9f), 1.0f).x, 0.0f);
  EXPECT_GT(material_spec_power(0.1f), material_spec_power(0.5f));
  EXPECT_FLOAT_EQ(material_spec_power(1.0f), 1.0f);
}

// The reference precision's octahedral normals keep every direction, including the ones
// facing away from the camera (z < 0) that the talk's X/Y encoding folds onto z > 0: over the
// whole sphere the round trip through float32 is exact to 1e-5 radians (measured as the chord,
// acos near 1 is too coarse in float); the talk's encoding errs by up to pi for z < 0.
TEST(Encoding, OctahedralNormalsRoundTripOverTheWholeSphere) {
  float worst = 0.0f, talk_worst = 0.0f;
  for (int i = 0; i <= 128; ++i)
    for (int j = 0; j < 128; ++j) {
      const float theta = 3.14159265f * float(i) / 128.0f;  // 0: +z, pi: -z
      const float phi = 6.2831853f * float(j) / 128.0f;
      const vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const vec2 e = encode_normal_octahedral(n);
      ASSERT_LE(std::max(std::abs(e.x), std::abs(e.y)), 1.0f + 1e-6f);  // the square: the lower half in its corners
      worst = std::max(worst, length(decode_normal_octahedral(e) - n));  // the chord: the angle, for small ones
      talk_worst = std::max(talk_worst, std::acos(std::clamp(dot(decode_normal(encode_normal(n)), n), -1.0f, 1.0f)));
    }
  EXPECT_LT(worst, 1e-5f);
  EXPECT_GT(talk_worst, 3.0f);
}

TEST(Encoding, ReferenceAccumulationIsUnscaledAndUnclamped) {
  const vec4 e = encode_accumulation_reference(vec3(3.5f, 0.25f, 7.0f), vec3(5.0f));
  EXPECT_FLOAT_EQ(e.x, 3.5f);
  EXPECT_FLOAT_EQ(e.z, 7.0f);
  EXPECT_FLOAT_EQ(e.w, 5.0f);  // the luminance of a grey irradiance is itself
  EXPECT_EQ(encode_accumulation_reference(vec3(-1.0f), vec3(-1.0f)), vec4(0.0f));
  EXPECT_FLOAT_EQ(decode_accumulation(encode_accumulation(vec3(3.5f), vec3(0.0f))).x, kAccumulationRange);  // the talk's clamps
}

// Reversed Z with the split: the world in stored [0, 1 - kWeaponDepthEnd], the weapon above;
// both map back to their projection's depth.
TEST(Encoding, ReversedDepthRangeSplitMapsBothProjectionsBack) {
  const float e = kWeaponDepthEnd;
  EXPECT_FALSE(is_weapon_depth_reference(0.0f));
  EXPECT_FALSE(is_weapon_depth_reference(1.0f - e));
  EXPECT_TRUE(is_weapon_depth_reference(1.0f - e + 1e-4f));
  EXPECT_FLOAT_EQ(world_depth_from_stored_reference(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(world_depth_from_stored_reference(1.0f - e), 1.0f);
  EXPECT_FLOAT_EQ(weapon_depth_from_stored_reference(1.0f), 1.0f);
  EXPECT_NEAR(weapon_depth_from_stored_reference(1.0f - 0.5f * e), 0.5f, 1e-5f);
}

}  // namespace
}  // namespace halogen::encoding
