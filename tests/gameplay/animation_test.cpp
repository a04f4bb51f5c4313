// Animation kernels on tiny hand-made clips: STEP, LINEAR and CUBICSPLINE sampling, clamping
// outside the keys, loop wrap, quaternion interpolation along the shorter arc; pose -> world
// matrices -> palette on SimpleSkin.
#include <cmath>

#include <gtest/gtest.h>

#include "halogen/gameplay/animation.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::gameplay {
namespace {

using render::AnimationPath;
using render::AnimationSampler;
using render::Interpolation;

AnimationSampler make_sampler(Interpolation interpolation, std::vector<float> times, std::vector<glm::vec4> values) {
  AnimationSampler s;
  s.interpolation = interpolation;
  s.times = std::move(times);
  s.values = std::move(values);
  return s;
}

glm::vec4 axis_angle(glm::vec3 axis, float angle) {  // (x, y, z, w)
  axis = glm::normalize(axis);
  return glm::vec4(axis * std::sin(0.5f * angle), std::cos(0.5f * angle));
}

// The rotation angle of a unit quaternion, in [0, pi].
float angle_of(const glm::vec4& q) { return 2.0f * std::acos(std::min(1.0f, std::abs(q.w))); }

TEST(AnimationSampling, StepHoldsTheEarlierKeyUntilTheNext) {
  const AnimationSampler s = make_sampler(Interpolation::step, {0.0f, 1.0f, 2.0f},
                                          {glm::vec4(1, 0, 0, 0), glm::vec4(2, 0, 0, 0), glm::vec4(3, 0, 0, 0)});
  EXPECT_EQ(sample(s, AnimationPath::translation, 0.0f).x, 1.0f);
  EXPECT_EQ(sample(s, AnimationPath::translation, 0.999f).x, 1.0f);
  EXPECT_EQ(sample(s, AnimationPath::translation, 1.0f).x, 2.0f);
  EXPECT_EQ(sample(s, AnimationPath::translation, 1.5f).x, 2.0f);
  EXPECT_EQ(sample(s, AnimationPath::translation, 2.0f).x, 3.0f);
}

TEST(AnimationSampling, LinearInterpolatesAndHoldsOutsideTheKeys) {
  const AnimationSampler s =
      make_sampler(Interpolation::linear, {1.0f, 3.0f}, {glm::vec4(0, 10, 0, 0), glm::vec4(4, 20, -2, 0)});
  const glm::vec4 mid = sample(s, AnimationPath::translation, 1.5f);
  EXPECT_FLOAT_EQ(mid.x, 1.0f);
  EXPECT_FLOAT_EQ(mid.y, 12.5f);
  EXPECT_FLOAT_EQ(mid.z, -0.5f);
  EXPECT_EQ(sample(s, AnimationPath::translation, 0.0f), glm::vec4(0, 10, 0, 0));  // before the first key
  EXPECT_EQ(sample(s, AnimationPath::translation, 9.0f), glm::vec4(4, 20, -2, 0));  // after the last
  const AnimationSampler one = make_sampler(Interpolation::linear, {0.5f}, {glm::vec4(7, 0, 0, 0)});
  EXPECT_EQ(sample(one, AnimationPath::scale, 3.0f).x, 7.0f);  // a single key is a constant
}

TEST(AnimationSampling, LinearRotationIsASlerpAlongTheShorterArc) {
  // 170 degrees about z, stored negated (w < 0): the same rotation, but a naive interpolation
  // from the identity would swing 190 degrees the other way.
  const glm::vec4 q170 = axis_angle({0, 0, 1}, glm::radians(170.0f));
  const AnimationSampler s = make_sampler(Interpolation::linear, {0.0f, 1.0f}, {glm::vec4(0, 0, 0, 1), -q170});
  const glm::vec4 half = sample(s, AnimationPath::rotation, 0.5f);
  EXPECT_NEAR(glm::length(half), 1.0f, 1e-6f);
  EXPECT_NEAR(angle_of(half), glm::radians(85.0f), 1e-5f);
  EXPECT_GT(half.z * half.w, 0.0f) << "turns the short way, +z";
  // Slerp, not nlerp: a quarter of the way is a quarter of the angle.
  EXPECT_NEAR(angle_of(sample(s, AnimationPath::rotation, 0.25f)), glm::radians(42.5f), 1e-5f);
  // Nearly identical keys take the normalised-lerp path and stay unit length.
  const AnimationSampler near = make_sampler(Interpolation::linear, {0.0f, 1.0f},
                                             {axis_angle({1, 0, 0}, 0.0f), axis_angle({1, 0, 0}, 1e-4f)});
  EXPECT_NEAR(glm::length(sample(near, AnimationPath::rotation, 0.3f)), 1.0f, 1e-6f);
}

TEST(AnimationSampling, CubicSplinePassesThroughItsKeysAndFollowsTheHermiteBasis) {
  // Keys at t = 1 and 3 (dt = 2): values 0 and 1 in x, out-tangent of key 0 = 2, in-tangent of key 1 = -1.
  const AnimationSampler s = make_sampler(
      Interpolation::cubic_spline, {1.0f, 3.0f},
      {glm::vec4(9, 0, 0, 0), glm::vec4(0, 0, 0, 0), glm::vec4(2, 0, 0, 0),     // key 0: in, value, out
       glm::vec4(-1, 0, 0, 0), glm::vec4(1, 0, 0, 0), glm::vec4(9, 0, 0, 0)});  // key 1
  EXPECT_FLOAT_EQ(sample(s, AnimationPath::translation, 1.0f).x, 0.0f);
  EXPECT_FLOAT_EQ(sample(s, AnimationPath::translation, 3.0f).x, 1.0f);
  for (double u : {0.25, 0.5, 0.8}) {
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    const double expected = h00 * 0.0 + h10 * 2.0 * 2.0 + h01 * 1.0 + h11 * 2.0 * -1.0;
    EXPECT_NEAR(sample(s, AnimationPath::translation, float(1.0 + 2.0 * u)).x, expected, 1e-6) << u;
  }
}

TEST(AnimationSampling, CubicSplineRotationIsNormalised) {
  const glm::vec4 a = axis_angle({0, 1, 0}, 0.0f), b = axis_angle({0, 1, 0}, 1.2f);
  const glm::vec4 zero(0.0f);
  const AnimationSampler s = make_sampler(Interpolation::cubic_spline, {0.0f, 1.0f}, {zero, a, zero, zero, b, zero});
  for (float t : {0.1f, 0.5f, 0.9f}) EXPECT_NEAR(glm::length(sample(s, AnimationPath::rotation, t)), 1.0f, 1e-6f);
  EXPECT_NEAR(angle_of(sample(s, AnimationPath::rotation, 0.5f)), 0.6f, 0.05f);  // zero tangents: symmetric
}

TEST(AnimationSampling, StepRotationDoesNotInterpolate) {
  const glm::vec4 q = axis_angle({1, 0, 0}, 1.0f);
  const AnimationSampler s = make_sampler(Interpolation::step, {0.0f, 1.0f}, {glm::vec4(0, 0, 0, 1), q});
  EXPECT_EQ(sample(s, AnimationPath::rotation, 0.99f), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(sample(s, AnimationPath::rotation, 1.0f), q);
}

TEST(ClipTime, LoopingWrapsIntoTheClipAndNonLoopingClamps) {
  EXPECT_FLOAT_EQ(clip_time(2.5f, 2.0f, true), 0.5f);
  EXPECT_FLOAT_EQ(clip_time(2.0f, 2.0f, true), 0.0f);
  EXPECT_FLOAT_EQ(clip_time(-0.5f, 2.0f, true), 1.5f);  // playing backwards wraps too
  EXPECT_FLOAT_EQ(clip_time(7.25f, 2.0f, true), 1.25f);
  EXPECT_FLOAT_EQ(clip_time(2.5f, 2.0f, false), 2.0f);
  EXPECT_FLOAT_EQ(clip_time(-1.0f, 2.0f, false), 0.0f);
  EXPECT_FLOAT_EQ(clip_time(3.0f, 0.0f, true), 0.0f);  // an empty clip
  EXPECT_FLOAT_EQ(clip_time(NAN, 2.0f, true), 0.0f);
  const float t = clip_time(std::nextafter(4.0f, 0.0f), 2.0f, true);
  EXPECT_GE(t, 0.0f);
  EXPECT_LT(t, 2.0f);
}

TEST(Pose, SampleClipOverwritesOnlyAnimatedNodesAndWorldMatricesComposeParentsFirst) {
  std::vector<render::NodeAsset> nodes(2);
  nodes[0].translation = {0, 1, 0};
  nodes[1].parent = 0;
  nodes[1].translation = {2, 0, 0};
  render::AnimationAsset clip;
  clip.samplers.push_back(
      make_sampler(Interpolation::linear, {0.0f, 1.0f}, {glm::vec4(0, 0, 0, 1), axis_angle({0, 0, 1}, glm::half_pi<float>())}));
  clip.channels.push_back({0, AnimationPath::rotation, 0});
  std::vector<JointPose> pose(2);
  rest_pose(nodes, pose);
  sample_clip(clip, 1.0f, pose);
  EXPECT_EQ(pose[1].translation, glm::vec3(2, 0, 0));  // untouched
  std::vector<glm::mat4> world(2);
  world_matrices(nodes, pose, world);
  // Node 1 sits 2 along its parent's x, which the parent's 90 degree turn maps to +y.
  const glm::vec3 p = glm::vec3(world[1][3]);
  EXPECT_NEAR(p.x, 0.0f, 1e-6f);
  EXPECT_NEAR(p.y, 3.0f, 1e-6f);
}

TEST(Pose, SimpleSkinPaletteAtRestAndMidClip) {
  const render::SceneAsset asset = render::load_gltf(render::asset_path("gltf/SimpleSkin/SimpleSkin.gltf"));
  ASSERT_EQ(asset.skins.size(), 1u);
  std::vector<JointPose> pose(asset.nodes.size());
  std::vector<glm::mat4> world(asset.nodes.size()), palette(2);
  rest_pose(asset.nodes, pose);
  world_matrices(asset.nodes, pose, world);
  skinning_matrices(asset.skins[0], world, palette);
  // At rest both joints map bind space by T(0, 1, 0) * T(-0.5, -1, 0).
  for (const glm::mat4& m : palette) EXPECT_EQ(glm::vec3(m[3]), glm::vec3(-0.5f, 0.0f, 0.0f));
  sample_clip(asset.animations[0], 1.0f, pose);  // the key at 1 s: 90 degrees about z
  world_matrices(asset.nodes, pose, world);
  skinning_matrices(asset.skins[0], world, palette);
  const glm::vec4 top = palette[1] * glm::vec4(0, 2, 0, 1);  // the strip's top-left vertex, all on joint 1
  EXPECT_NEAR(top.x, -1.0f, 1e-3f);
  EXPECT_NEAR(top.y, 0.5f, 1e-3f);
}

}  // namespace
}  // namespace halogen::gameplay
