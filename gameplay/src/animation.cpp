// See animation.h.
#include "halogen/gameplay/animation.h"

#include <algorithm>
#include <cmath>

namespace halogen::gameplay {

namespace {
template <typename T>
T wrap_clip_time(T time, T duration, bool loop) {
  if (!(duration > T(0)) || !std::isfinite(time)) return T(0);
  if (!loop) return std::clamp(time, T(0), duration);
  T t = std::fmod(time, duration);
  if (t < T(0)) t += duration;
  return t < duration ? t : T(0);  // fmod of a value just below a multiple can round up to it
}
}  // namespace

float clip_time(float time, float duration, bool loop) { return wrap_clip_time(time, duration, loop); }
double clip_time(double time, double duration, bool loop) { return wrap_clip_time(time, duration, loop); }

glm::vec4 slerp_shortest(const glm::vec4& a, const glm::vec4& b_in, float u) {
  glm::vec4 b = b_in;
  float d = glm::dot(a, b);
  if (d < 0.0f) {  // q and -q are the same rotation: take the shorter way round
    b = -b;
    d = -d;
  }
  if (d > 0.9995f) return glm::normalize(a + u * (b - a));
  const float theta = std::acos(std::min(d, 1.0f));
  const float s = std::sin(theta);
  return (std::sin((1.0f - u) * theta) / s) * a + (std::sin(u * theta) / s) * b;
}

glm::vec4 sample(const render::AnimationSampler& sampler, render::AnimationPath path, float time) {
  const std::vector<float>& times = sampler.times;
  const bool cubic = sampler.interpolation == render::Interpolation::cubic_spline;
  const std::size_t stride = cubic ? 3 : 1;
  auto value = [&](std::size_t key) { return sampler.values[key * stride + (cubic ? 1 : 0)]; };
  if (times.empty() || sampler.values.size() < times.size() * stride) return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  if (!(time > times.front())) return value(0);
  if (time >= times.back()) return value(times.size() - 1);
  // times[k] <= time < times[k + 1]
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) - times.begin()) - 1;
  const float t0 = times[k], t1 = times[k + 1];
  const float dt = t1 - t0;
  const float u = (time - t0) / dt;
  const bool rotation = path == render::AnimationPath::rotation;
  switch (sampler.interpolation) {
    case render::Interpolation::step: return value(k);
    case render::Interpolation::linear:
      return rotation ? slerp_shortest(value(k), value(k + 1), u) : value(k) + u * (value(k + 1) - value(k));
    case render::Interpolation::cubic_spline: {
      // glTF 2.0 Appendix C: p(u) = h00 v_k + h10 dt b_k + h01 v_k+1 + h11 dt a_k+1, with b_k
      // the out-tangent of key k and a_k+1 the in-tangent of key k+1.
      const float u2 = u * u, u3 = u2 * u;
      const float h00 = 2.0f * u3 - 3.0f * u2 + 1.0f;
      const float h10 = u3 - 2.0f * u2 + u;
      const float h01 = -2.0f * u3 + 3.0f * u2;
      const float h11 = u3 - u2;
      const glm::vec4 b_k = sampler.values[k * 3 + 2];
      const glm::vec4 a_k1 = sampler.values[(k + 1) * 3 + 0];
      const glm::vec4 p = h00 * value(k) + h10 * dt * b_k + h01 * value(k + 1) + h11 * dt * a_k1;
      if (!rotation) return p;
      const float len = glm::length(p);
      return len > 1e-12f ? p / len : value(k);
    }
  }
  return value(k);
}

void rest_pose(std::span<const render::NodeAsset> nodes, std::span<JointPose> pose) {
  for (std::size_t i = 0; i < nodes.size() && i < pose.size(); ++i)
    pose[i] = {nodes[i].translation, nodes[i].rotation, nodes[i].scale};
}

void sample_clip(const render::AnimationAsset& clip, float time, std::span<JointPose> pose) {
  for (const render::AnimationChannel& ch : clip.channels) {
    if (ch.node >= pose.size() || ch.sampler >= clip.samplers.size()) continue;  // the loader never makes these
    const glm::vec4 v = sample(clip.samplers[ch.sampler], ch.path, time);
    JointPose& p = pose[ch.node];
    switch (ch.path) {
      case render::AnimationPath::translation: p.translation = glm::vec3(v); break;
      case render::AnimationPath::rotation: p.rotation = glm::quat(v.w, v.x, v.y, v.z); break;
      case render::AnimationPath::scale: p.scale = glm::vec3(v); break;
    }
  }
}

void world_matrices(std::span<const render::NodeAsset> nodes, std::span<const JointPose> pose,
                    std::span<glm::mat4> world) {
  for (std::size_t i = 0; i < nodes.size() && i < pose.size() && i < world.size(); ++i) {
    const glm::mat4 local = render::trs_matrix(pose[i].translation, pose[i].rotation, pose[i].scale);
    world[i] = nodes[i].parent >= 0 ? world[nodes[i].parent] * local : local;
  }
}

void skinning_matrices(const render::SkinAsset& skin, std::span<const glm::mat4> world, std::span<glm::mat4> palette) {
  for (std::size_t j = 0; j < skin.joints.size() && j < palette.size(); ++j)
    palette[j] = world[skin.joints[j]] * skin.inverse_bind[j];
}

}  // namespace halogen::gameplay
