// Animation kernels: a clip sampled at a time into per-node local transforms, the pose turned
// into node world matrices and a skin's matrix palette. Pure functions over plain data (the
// clips and skeletons load_gltf puts in render::SceneAsset); AnimationSystem
// (animation_system.h) runs them per entity inside jobs, and the tests call them directly.
#pragma once

#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "halogen/render/scene_asset.h"

namespace halogen::gameplay {

// One node's local transform: translate * rotate * scale.
struct JointPose {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

// A clip's local time for an accumulated `time`: wrapped into [0, duration) when looping
// (negative times wrap backwards), clamped to [0, duration] otherwise. A clip of duration 0
// always samples at 0.
float clip_time(float time, float duration, bool loop);
double clip_time(double time, double duration, bool loop);

// The sampler's value at `time`, held at its first and last keys outside their range.
// Translation and scale: xyz. Rotation: a unit quaternion (x, y, z, w); LINEAR is a slerp
// along the shorter arc (the second key is negated when the two keys' dot product is
// negative), STEP holds the earlier key, CUBICSPLINE is glTF's Hermite spline, normalised.
glm::vec4 sample(const render::AnimationSampler& sampler, render::AnimationPath path, float time);

// Shortest-arc spherical interpolation of two unit quaternions stored (x, y, z, w); falls back
// to a normalised lerp when they are nearly parallel.
glm::vec4 slerp_shortest(const glm::vec4& a, const glm::vec4& b, float u);

// pose[i] = the rest transform of nodes[i]. Spans must have the same size.
void rest_pose(std::span<const render::NodeAsset> nodes, std::span<JointPose> pose);

// Overwrites the pose of every node `clip` animates with its value at `time` (a clip time,
// see clip_time); other nodes keep what `pose` holds (usually the rest pose).
void sample_clip(const render::AnimationAsset& clip, float time, std::span<JointPose> pose);

// world[i] = world[parent(i)] * local(pose[i]); parents precede children in `nodes`.
void world_matrices(std::span<const render::NodeAsset> nodes, std::span<const JointPose> pose,
                    std::span<glm::mat4> world);

// palette[j] = world[skin.joints[j]] * skin.inverse_bind[j]: bind space -> skeleton space.
void skinning_matrices(const render::SkinAsset& skin, std::span<const glm::mat4> world, std::span<glm::mat4> palette);

}  // namespace halogen::gameplay
