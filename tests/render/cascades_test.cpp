// Cascade math on the CPU: split distances, the slice bounding sphere, and the stabilised light
// matrices (no rotation or resize with the camera, origin on a texel corner, sub-texel motion
// keeps the matrix bits).
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/cascades.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

View camera_at(glm::vec3 eye, float yaw, float pitch) {
  glm::mat4 world = glm::translate(glm::mat4(1.0f), eye);
  world = glm::rotate(world, yaw, glm::vec3(0, 1, 0));
  world = glm::rotate(world, pitch, glm::vec3(1, 0, 0));
  return make_view(world, 0.9f, 16.0f / 9.0f, 0.1f, 200.0f);
}

DirectionalLight casting_sun() {
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.3f));
  sun.cast_shadows = true;
  return sun;
}

bool same_bits(const glm::mat4& a, const glm::mat4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CascadeSplits, PracticalSchemeLiesBetweenLinearAndLogarithmic) {
  CascadeSettings s;
  s.count = 4;
  s.shadow_distance = 80.0f;
  s.split_lambda = 0.0f;
  const auto linear = cascade_splits(s, 0.1f, 200.0f);
  s.split_lambda = 1.0f;
  const auto log = cascade_splits(s, 0.1f, 200.0f);
  s.split_lambda = 0.75f;
  const auto mixed = cascade_splits(s, 0.1f, 200.0f);
  EXPECT_NEAR(linear[0], 0.1f + 79.9f * 0.25f, 1e-3f);
  EXPECT_NEAR(log[0], 0.1f * std::pow(800.0f, 0.25f), 1e-3f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(log[c], mixed[c]);
    EXPECT_LT(mixed[c], linear[c]);
    EXPECT_LT(mixed[c], mixed[c + 1]);
  }
  EXPECT_EQ(mixed[3], 80.0f);
}

TEST(CascadeSplits, ShadowDistanceIsClampedToTheFarPlaneAndUnusedCascadesAreZero) {
  CascadeSettings s;
  s.count = 2;
  s.shadow_distance = 500.0f;
  const auto splits = cascade_splits(s, 0.1f, 50.0f);
  EXPECT_EQ(splits[1], 50.0f);
  EXPECT_EQ(splits[2], 0.0f);
  EXPECT_EQ(splits[3], 0.0f);
}

TEST(CascadeSplits, ArtistSplitsAreUsedAsGiven) {
  CascadeSettings s;
  s.count = 3;
  s.splits = {4.0f, 12.0f, 30.0f, 0.0f};
  const auto splits = cascade_splits(s, 0.1f, 200.0f);
  EXPECT_EQ(splits[0], 4.0f);
  EXPECT_EQ(splits[1], 12.0f);
  EXPECT_EQ(splits[2], 30.0f);
}

TEST(CascadeSplits, AbsurdSettingsAreRejectedWithTheReason) {
  CascadeSettings s;
  s.count = 5;
  EXPECT_THROW(cascade_splits(s, 0.1f, 100.0f), Error);
  s.count = 0;
  EXPECT_THROW(cascade_splits(s, 0.1f, 100.0f), Error);
  s.count = 2;
  s.splits = {10.0f, 5.0f, 0.0f, 0.0f};
  try {
    cascade_splits(s, 0.1f, 100.0f);
    FAIL() << "decreasing splits accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("split 1"), std::string::npos) << e.what();
  }
  s.splits = {};
  s.shadow_distance = -3.0f;
  EXPECT_THROW(cascade_splits(s, 0.1f, 100.0f), Error);
}

TEST(SliceBoundingSphere, HoldsEveryCornerOfTheSlice) {
  const glm::mat4 proj = make_view(glm::mat4(1.0f), 1.2f, 2.0f, 0.1f, 100.0f).proj;
  const float tx = 1.0f / proj[0][0], ty = 1.0f / std::abs(proj[1][1]);
  for (auto [n, f] : {std::pair{0.1f, 5.0f}, {5.0f, 20.0f}, {20.0f, 21.0f}, {0.1f, 100.0f}}) {
    const SliceSphere s = slice_bounding_sphere(proj, n, f);
    float farthest = 0.0f;
    for (float z : {n, f})
      for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f})
          farthest = std::max(farthest, glm::length(glm::vec3(sx * z * tx, sy * z * ty, -z + s.centre_depth)));
    EXPECT_LE(farthest, s.radius * 1.0001f) << n << ".." << f;
    EXPECT_GE(farthest, s.radius * 0.999f) << "not the tightest sphere for " << n << ".." << f;
  }
}

TEST(StabilisedCascades, NeitherTurnNorResizeWithTheCamera) {
  const DirectionalLight sun = casting_sun();
  const SunShadow a = compute_sun_shadow(camera_at({0, 2, 0}, 0.0f, 0.0f), sun, 0, glm::dvec3(0.0));
  const SunShadow b = compute_sun_shadow(camera_at({0, 2, 0}, 1.3f, -0.4f), sun, 0, glm::dvec3(0.0));
  ASSERT_EQ(a.count, 4u);
  for (uint32_t c = 0; c < a.count; ++c) {
    // The upper 3x3 (orientation and scale) is the same bits; only the translation differs.
    for (int col = 0; col < 3; ++col) EXPECT_EQ(a.view_proj[c][col], b.view_proj[c][col]) << "cascade " << c;
    EXPECT_EQ(a.texel_world[c], b.texel_world[c]);
  }
}

TEST(StabilisedCascades, ProjectTheWorldOriginOntoATexelCorner) {
  const SunShadow s = compute_sun_shadow(camera_at({3.3f, 2.0f, -7.7f}, 0.4f, -0.2f), casting_sun(), 0, glm::dvec3(0.0));
  for (uint32_t c = 0; c < s.count; ++c) {
    const glm::vec4 origin = s.view_proj[c] * glm::vec4(0, 0, 0, 1);
    for (int axis = 0; axis < 2; ++axis) {
      const double texel = (double(origin[axis]) * 0.5 + 0.5) * kCascadeSize;
      EXPECT_NEAR(texel, std::round(texel), 1e-3) << "cascade " << c << " axis " << axis;
    }
  }
}

TEST(StabilisedCascades, HoldTheirSliceInsideTheMap) {
  const View v = camera_at({1, 2, 3}, 0.7f, -0.3f);
  const SunShadow s = compute_sun_shadow(v, casting_sun(), 0, glm::dvec3(0.0));
  const glm::mat4 camera_world = glm::inverse(v.view);
  const float tx = 1.0f / v.proj[0][0], ty = 1.0f / std::abs(v.proj[1][1]);
  for (uint32_t c = 0; c < s.count; ++c) {
    const float n = c == 0 ? v.znear : s.split_far[c - 1];
    for (float z : {n, s.split_far[c]})
      for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f}) {
          const glm::vec4 world = camera_world * glm::vec4(sx * z * tx, sy * z * ty, -z, 1.0f);
          const glm::vec4 clip = s.view_proj[c] * world;
          EXPECT_LE(std::abs(clip.x), 1.0f + 1e-4f);
          EXPECT_LE(std::abs(clip.y), 1.0f + 1e-4f);
          EXPECT_GE(clip.z, 0.0f);
          EXPECT_LE(clip.z, 1.0f);
        }
  }
}

// Sub-texel camera motion: the stabilised matrices keep their bits except when the rounding
// moves a cascade by one whole texel; the naive fit changes on every step.
TEST(StabilisedCascades, SubTexelMotionKeepsTheMatrixBits) {
  const DirectionalLight sun = casting_sun();
  DirectionalLight naive_sun = sun;
  naive_sun.cascades.stabilize = false;
  const float texel0 = compute_sun_shadow(camera_at({0, 2, 0}, 0, 0), sun, 0, glm::dvec3(0.0)).texel_world[0];
  int stable_changes = 0, naive_changes = 0;
  SunShadow prev = compute_sun_shadow(camera_at({0, 2, 0}, 0, 0), sun, 0, glm::dvec3(0.0));
  SunShadow prev_naive = compute_sun_shadow(camera_at({0, 2, 0}, 0, 0), naive_sun, 0, glm::dvec3(0.0));
  for (int i = 1; i <= 60; ++i) {
    // A total drift of under one texel of the finest cascade, translation and rotation.
    const View v = camera_at({texel0 * 0.012f * i, 2.0f, -texel0 * 0.008f * i}, 1e-5f * i, -0.5e-5f * i);
    const SunShadow s = compute_sun_shadow(v, sun, 0, glm::dvec3(0.0));
    const SunShadow n = compute_sun_shadow(v, naive_sun, 0, glm::dvec3(0.0));
    for (uint32_t c = 0; c < s.count; ++c) {
      stable_changes += same_bits(s.view_proj[c], prev.view_proj[c]) ? 0 : 1;
      naive_changes += same_bits(n.view_proj[c], prev_naive.view_proj[c]) ? 0 : 1;
    }
    prev = s;
    prev_naive = n;
  }
  EXPECT_LE(stable_changes, 4 * 2) << "more than two whole-texel moves per cascade";
  EXPECT_EQ(naive_changes, 4 * 60);
}

TEST(CascadeCasters, KeepsCastersTowardsTheSunAndDropsThoseBesideOrBeyond) {
  const SunShadow s = compute_sun_shadow(camera_at({0, 2, 0}, 0, 0), casting_sun(), 0, glm::dvec3(0.0));
  const glm::mat4& m = s.view_proj[0];
  const glm::mat4 inv = glm::inverse(m);
  const glm::vec3 centre = glm::vec3(inv * glm::vec4(0, 0, 0.5f, 1));
  const glm::vec3 toward_sun = -casting_sun().direction;
  EXPECT_TRUE(cascade_caster_visible(m, glm::vec4(centre, 0.5f)));
  EXPECT_TRUE(cascade_caster_visible(m, glm::vec4(centre + toward_sun * 500.0f, 0.5f)));  // far up: casts
  EXPECT_FALSE(cascade_caster_visible(m, glm::vec4(centre - toward_sun * 500.0f, 0.5f)));  // beyond the far side
  const glm::vec3 beside = glm::vec3(inv * glm::vec4(3.0f, 0, 0.5f, 1));
  EXPECT_FALSE(cascade_caster_visible(m, glm::vec4(beside, 0.5f)));
}

}  // namespace
}  // namespace halogen::render
