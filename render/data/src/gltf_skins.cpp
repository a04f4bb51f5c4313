// Skins and animations of a glTF model (load_gltf's second half): joints, inverse bind
// matrices, influences renormalised, clips sampled into SceneAsset's plain arrays; and the strict
// mode's check of the accessor data itself.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "gltf_detail.h"
#include "gltf_validate.h"

namespace halogen::render::gltf_detail {

// --- skins -------------------------------------------------------------------------------

// Reads a JOINTS_n / WEIGHTS_n pair of `count` vertices as floats (joints are exact integers).
bool read_influence_set(const tinygltf::Model& model, int joints, int weights, std::size_t count,
                        std::vector<glm::vec4>& j, std::vector<glm::vec4>& w, std::string& why) {
  if (joints < 0 || weights < 0) {
    why = "JOINTS and WEIGHTS must come in pairs";
    return false;
  }
  if (!read_floats<4>(model, joints, j, why) || !read_floats<4>(model, weights, w, why)) return false;
  const int jt = model.accessors[joints].componentType;
  if (jt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && jt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    why = "joint accessor " + std::to_string(joints) + " is not unsigned byte or short";
    return false;
  }
  const int wt = model.accessors[weights].componentType;
  if (wt != TINYGLTF_COMPONENT_TYPE_FLOAT && wt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      wt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    why = "weight accessor " + std::to_string(weights) + " is not float or normalized unsigned byte/short";
    return false;
  }
  if (j.size() != count || w.size() != count) {
    why = "joints/weights have " + std::to_string(j.size()) + "/" + std::to_string(w.size()) + " entries for " +
          std::to_string(count) + " vertices";
    return false;
  }
  return true;
}

// Up to eight (joint, weight) pairs -> the four largest weights, renormalised to sum 1.
// Non-finite and negative weights count as 0; all-zero weights bind the vertex to joint 0.
SkinVertex make_skin_vertex(const float* joints, const float* weights, int n, InfluenceStats& stats) {
  std::pair<float, uint16_t> inf[8];
  int nonzero = 0;
  for (int i = 0; i < n; ++i) {
    const float wi = std::isfinite(weights[i]) && weights[i] > 0.0f ? weights[i] : 0.0f;
    inf[i] = {wi, static_cast<uint16_t>(joints[i])};
    nonzero += wi > 0.0f ? 1 : 0;
  }
  // Largest first; ties keep the file's order (stable), so the result is deterministic.
  std::stable_sort(inf, inf + n, [](const auto& a, const auto& b) { return a.first > b.first; });
  if (nonzero > 4) stats.over_four += 1;
  SkinVertex v;
  float sum = 0.0f;
  for (int i = 0; i < 4 && i < n; ++i) sum += inf[i].first;
  if (!(sum > 0.0f)) {
    stats.zero_weight += 1;
    return v;  // joint 0, weight 1
  }
  for (int i = 0; i < 4; ++i) {
    const bool used = i < n && inf[i].first > 0.0f;
    v.joints[i] = used ? inf[i].second : 0;
    v.weights[i] = used ? inf[i].first / sum : 0.0f;
  }
  return v;
}

template <int N>
bool all_finite(const glm::vec<N, float>& v) {
  for (int c = 0; c < N; ++c)
    if (!std::isfinite(v[c])) return false;
  return true;
}

// Rest local transform of a glTF node as TRS (a `matrix` is decomposed; a mirrored matrix
// keeps its reflection in a negative x scale). Returns false if it is not finite.
bool node_trs(const tinygltf::Node& node, glm::vec3& t, glm::quat& r, glm::vec3& s) {
  t = glm::vec3(0.0f);
  r = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  s = glm::vec3(1.0f);
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    t = glm::vec3(m[3]);
    glm::mat3 rot(m);
    s = glm::vec3(glm::length(rot[0]), glm::length(rot[1]), glm::length(rot[2]));
    if (glm::determinant(rot) < 0.0f) s.x = -s.x;
    if (std::abs(s.x) > 1e-20f && std::abs(s.y) > 1e-20f && std::abs(s.z) > 1e-20f) {
      rot[0] /= s.x;
      rot[1] /= s.y;
      rot[2] /= s.z;
      r = glm::normalize(glm::quat_cast(rot));
    }
  } else {
    if (node.translation.size() == 3) t = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    if (node.rotation.size() == 4) {
      r = glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                    static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
      const float len = glm::length(r);
      r = len > 0.0f && std::isfinite(len) ? r / len : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    }
    if (node.scale.size() == 3) s = glm::vec3(node.scale[0], node.scale[1], node.scale[2]);
  }
  return all_finite(t) && all_finite(s) && all_finite(glm::vec4(r.x, r.y, r.z, r.w));
}

bool finite_matrix(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!all_finite(m[c])) return false;
  return true;
}

// Skeletons: SceneAsset::nodes (every joint and its ancestors, parents first) and skins.
// A skin's inverse bind matrices from `accessor`. Missing ones are identities (glTF); unusable
// ones are rebuilt from the rest pose, i.e. the mesh is taken as bound in the pose the file's
// nodes describe.
static std::vector<glm::mat4> inverse_bind_matrices(const tinygltf::Model& model, int accessor,
                                                    const std::vector<uint32_t>& joints,
                                                    const std::vector<glm::mat4>& rest_world,
                                                    const std::string& label, const LoadContext& lc) {
  std::vector<glm::mat4> out;
  out.assign(joints.size(), glm::mat4(1.0f));
  if (accessor >= 0) {
    std::string why;
    std::size_t stride = 0;
    const unsigned char* data = accessor_data(model, accessor, stride, why);
    const tinygltf::Accessor* a = data ? &model.accessors[accessor] : nullptr;
    if (a && (a->type != TINYGLTF_TYPE_MAT4 || a->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT))
      why = "accessor " + std::to_string(accessor) + " is not a float MAT4";
    else if (a && a->count != joints.size())
      why = std::to_string(a->count) + " inverse bind matrices for " + std::to_string(joints.size()) +
            " joints";
    if (!why.empty()) {
      lc.warn(label + ": inverse bind matrices unusable (" + why + "); rebuilt from the rest pose");
      for (std::size_t j = 0; j < joints.size(); ++j) out[j] = glm::inverse(rest_world[joints[j]]);
    } else {
      std::size_t bad = 0;
      for (std::size_t j = 0; j < joints.size(); ++j) {
        glm::mat4 m;
        std::memcpy(glm::value_ptr(m), data + j * stride, sizeof m);
        if (!finite_matrix(m) || std::abs(glm::determinant(m)) < 1e-30f) {
          m = glm::inverse(rest_world[joints[j]]);
          ++bad;
        }
        out[j] = m;
      }
      if (bad)
        lc.warn(label + ": " + std::to_string(bad) +
                " inverse bind matrices are not finite or singular; rebuilt from the rest pose");
    }
  }
  return out;
}

// Returns, per glTF skin, its index in scene.skins or -1 when it was dropped.
std::vector<int32_t> load_skins(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
  const int node_count = static_cast<int>(model.nodes.size());
  std::vector<int32_t> skin_map(model.skins.size(), -1);
  if (model.skins.empty()) return skin_map;

  std::vector<int> parent(node_count, -1);
  for (int i = 0; i < node_count; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= node_count || c == i) continue;  // reported by the hierarchy walk
      if (parent[c] < 0) parent[c] = i;
      else if (parent[c] != i) lc.warn("node " + std::to_string(c) + " has several parents; the first is kept");
    }
  // Depth (ancestor count) of a node, or -1 if walking up loops.
  auto depth_of = [&](int n) {
    int d = 0;
    for (int p = parent[n]; p >= 0; p = parent[p])
      if (++d > node_count) return -1;
    return d;
  };

  std::vector<int> depth(node_count, -2);  // -2: not needed
  std::vector<uint8_t> skin_ok(model.skins.size(), 0);
  for (std::size_t si = 0; si < model.skins.size(); ++si) {
    const tinygltf::Skin& skin = model.skins[si];
    const std::string label = "skin " + std::to_string(si);
    if (skin.joints.empty()) {
      lc.warn(label + " has no joints; dropped, its meshes are drawn unskinned");
      continue;
    }
    if (skin.joints.size() > 65535) {
      lc.warn(label + " has " + std::to_string(skin.joints.size()) + " joints (at most 65535); dropped");
      continue;
    }
    bool ok = true;
    for (std::size_t j = 0; j < skin.joints.size() && ok; ++j) {
      const int n = skin.joints[j];
      if (n < 0 || n >= node_count) {
        lc.warn(label + " joint " + std::to_string(j) + " names node " + std::to_string(n) + " of " +
                std::to_string(node_count) + "; skin dropped, its meshes are drawn unskinned");
        ok = false;
      } else if (depth_of(n) < 0) {
        lc.warn(label + " joint " + std::to_string(j) + " (node " + std::to_string(n) +
                ") sits in a cyclic hierarchy; skin dropped, its meshes are drawn unskinned");
        ok = false;
      }
    }
    if (!ok) continue;
    skin_ok[si] = 1;
    for (int n : skin.joints)
      for (int a = n; a >= 0 && depth[a] == -2; a = parent[a]) depth[a] = depth_of(a);
  }

  // Parents first: by depth, then by glTF index (deterministic).
  std::vector<int> order;
  for (int i = 0; i < node_count; ++i)
    if (depth[i] >= 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  std::vector<int32_t> node_map(node_count, -1);
  for (int gi : order) {
    node_map[gi] = static_cast<int32_t>(scene.nodes.size());
    const tinygltf::Node& src = model.nodes[gi];
    NodeAsset n;
    n.name = src.name.empty() ? "node" + std::to_string(gi) : src.name;
    n.parent = parent[gi] >= 0 ? node_map[parent[gi]] : -1;
    n.gltf_node = gi;
    if (!node_trs(src, n.translation, n.rotation, n.scale)) {
      lc.warn("node " + std::to_string(gi) + " has a non-finite transform; its rest pose is the identity");
      n.translation = glm::vec3(0.0f);
      n.rotation = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      n.scale = glm::vec3(1.0f);
    }
    scene.nodes.push_back(n);
  }
  std::vector<glm::mat4> rest_world(scene.nodes.size());
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const NodeAsset& n = scene.nodes[i];
    const glm::mat4 local = trs_matrix(n.translation, n.rotation, n.scale);
    rest_world[i] = n.parent >= 0 ? rest_world[n.parent] * local : local;
  }

  for (std::size_t si = 0; si < model.skins.size(); ++si) {
    if (!skin_ok[si]) continue;
    const tinygltf::Skin& src = model.skins[si];
    const std::string label = "skin " + std::to_string(si);
    SkinAsset skin;
    skin.name = src.name.empty() ? "skin" + std::to_string(si) : src.name;
    for (int n : src.joints) skin.joints.push_back(static_cast<uint32_t>(node_map[n]));
    skin.inverse_bind = inverse_bind_matrices(model, src.inverseBindMatrices, skin.joints, rest_world, label, lc);
    skin_map[si] = static_cast<int32_t>(scene.skins.size());
    scene.skins.push_back(std::move(skin));
  }
  return skin_map;
}

// --- animations --------------------------------------------------------------------------

const char* path_name(AnimationPath p) {
  return p == AnimationPath::translation ? "translation" : p == AnimationPath::rotation ? "rotation" : "scale";
}

// Reads one sampler; returns false with `why` when it is unusable.
bool read_sampler(const tinygltf::Model& model, const tinygltf::AnimationSampler& src, AnimationSampler& out,
                  int& components, std::string& why) {
  if (src.interpolation == "STEP") out.interpolation = Interpolation::step;
  else if (src.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::cubic_spline;
  else if (src.interpolation == "LINEAR" || src.interpolation.empty()) out.interpolation = Interpolation::linear;
  else {
    why = "unknown interpolation '" + src.interpolation + "'";
    return false;
  }
  std::vector<glm::vec1> times;
  if (!read_floats<1>(model, src.input, times, why)) return false;
  if (model.accessors[src.input].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
    why = "input accessor " + std::to_string(src.input) + " is not float";
    return false;
  }
  if (times.empty()) {
    why = "no keyframes";
    return false;
  }
  out.times.resize(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    out.times[i] = times[i].x;
    if (!std::isfinite(out.times[i])) {
      why = "key time " + std::to_string(i) + " is not finite";
      return false;
    }
    if (i > 0 && !(out.times[i] > out.times[i - 1])) {
      why = "key times are not strictly increasing (key " + std::to_string(i) + ": " + std::to_string(out.times[i]) +
            " after " + std::to_string(out.times[i - 1]) + ")";
      return false;
    }
  }
  if (src.output < 0 || src.output >= static_cast<int>(model.accessors.size())) {
    why = "output accessor " + std::to_string(src.output) + " does not exist";
    return false;
  }
  components = tinygltf::GetNumComponentsInType(model.accessors[src.output].type);
  if (components == 3) {
    std::vector<glm::vec3> v;
    if (!read_floats<3>(model, src.output, v, why)) return false;
    for (const glm::vec3& x : v) out.values.emplace_back(x, 0.0f);
  } else if (components == 4) {
    if (!read_floats<4>(model, src.output, out.values, why)) return false;
  } else {
    why = "output accessor " + std::to_string(src.output) + " has " + std::to_string(components) +
          " components (VEC3 or VEC4 expected)";
    return false;
  }
  const std::size_t per_key = out.interpolation == Interpolation::cubic_spline ? 3 : 1;
  if (out.values.size() != per_key * out.times.size()) {
    why = std::to_string(out.values.size()) + " output values for " + std::to_string(out.times.size()) + " keys" +
          (per_key == 3 ? " (CUBICSPLINE needs 3 per key)" : "");
    return false;
  }
  for (std::size_t i = 0; i < out.values.size(); ++i)
    if (!all_finite(out.values[i])) {
      why = "output value " + std::to_string(i) + " is not finite";
      return false;
    }
  return true;
}

void load_animations(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
  std::vector<int32_t> node_map(model.nodes.size(), -1);
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) node_map[scene.nodes[i].gltf_node] = static_cast<int32_t>(i);
  for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& src = model.animations[ai];
    AnimationAsset anim;
    anim.name = src.name.empty() ? "animation" + std::to_string(ai) : src.name;
    const std::string label = "animation '" + anim.name + "'";
    // Samplers: unusable ones are reported once and their channels dropped.
    std::vector<int32_t> sampler_map(src.samplers.size(), -1);
    std::vector<int> components(src.samplers.size(), 0);
    for (std::size_t s = 0; s < src.samplers.size(); ++s) {
      AnimationSampler sampler;
      std::string why;
      if (!read_sampler(model, src.samplers[s], sampler, components[s], why)) {
        lc.warn(label + " sampler " + std::to_string(s) + " dropped: " + why);
        continue;
      }
      sampler_map[s] = static_cast<int32_t>(anim.samplers.size());
      anim.samplers.push_back(std::move(sampler));
    }
    std::size_t outside = 0, morph = 0;
    std::vector<uint8_t> used(anim.samplers.size(), 0);
    for (std::size_t c = 0; c < src.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = src.channels[c];
      const std::string clabel = label + " channel " + std::to_string(c);
      if (ch.target_path == "weights") {
        ++morph;
        continue;
      }
      AnimationChannel out;
      if (ch.target_path == "translation") out.path = AnimationPath::translation;
      else if (ch.target_path == "rotation") out.path = AnimationPath::rotation;
      else if (ch.target_path == "scale") out.path = AnimationPath::scale;
      else {
        lc.warn(clabel + " dropped: unknown path '" + ch.target_path + "'");
        continue;
      }
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(model.nodes.size())) {
        lc.warn(clabel + " dropped: target node " + std::to_string(ch.target_node) + " of " +
                std::to_string(model.nodes.size()));
        continue;
      }
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(src.samplers.size())) {
        lc.warn(clabel + " dropped: sampler " + std::to_string(ch.sampler) + " of " +
                std::to_string(src.samplers.size()));
        continue;
      }
      if (sampler_map[ch.sampler] < 0) continue;  // already reported with the sampler
      const int want = out.path == AnimationPath::rotation ? 4 : 3;
      if (components[ch.sampler] != want) {
        lc.warn(clabel + " dropped: " + path_name(out.path) + " needs VEC" + std::to_string(want) + " values");
        continue;
      }
      if (node_map[ch.target_node] < 0) {
        ++outside;
        continue;
      }
      out.node = static_cast<uint32_t>(node_map[ch.target_node]);
      out.sampler = static_cast<uint32_t>(sampler_map[ch.sampler]);
      used[out.sampler] = 1;
      anim.channels.push_back(out);
    }
    if (outside)
      lc.warn(label + ": " + std::to_string(outside) +
              " channels animate nodes outside every skeleton (rigid node animation is not supported); ignored");
    if (morph) lc.warn(label + ": " + std::to_string(morph) + " morph-weight channels ignored (unsupported)");
    for (std::size_t s = 0; s < anim.samplers.size(); ++s) {
      AnimationSampler& sampler = anim.samplers[s];
      if (!used[s]) continue;
      anim.duration = std::max(anim.duration, sampler.times.back());
    }
    // Rotation keys are unit quaternions (tangents of cubic splines are left as they are).
    for (const AnimationChannel& ch : anim.channels) {
      if (ch.path != AnimationPath::rotation) continue;
      AnimationSampler& sampler = anim.samplers[ch.sampler];
      const std::size_t per_key = sampler.interpolation == Interpolation::cubic_spline ? 3 : 1;
      for (std::size_t k = 0; k < sampler.times.size(); ++k) {
        glm::vec4& q = sampler.values[k * per_key + (per_key == 3 ? 1 : 0)];
        const float len = glm::length(q);
        q = len > 1e-12f ? q / len : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
      }
    }
    scene.animations.push_back(std::move(anim));
  }
}

// What the glTF-Validator checks in the vertex data Halogen reads (ACCESSOR_INVALID_FLOAT,
// ACCESSOR_VECTOR3_NON_UNIT, ACCESSOR_INVALID_SIGN): refused in strict mode; in lenient mode
// the loader's fallbacks apply (non-finite positions to the origin, normals renormalised).
void check_vertex_data(const LoadContext& lc, const std::string& ptr, const std::vector<glm::vec3>& pos, const std::vector<glm::vec3>& nrm,
                       const std::vector<glm::vec2>& uv, const std::vector<glm::vec4>& tng, bool has_normals,
                       bool has_uv, bool has_tangents) {
  auto first = [](const auto& values, auto bad) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (bad(values[i])) return static_cast<std::ptrdiff_t>(i);
    return -1;
  };
  auto non_finite = [](const auto& v) {
    for (int c = 0; c < v.length(); ++c)
      if (!std::isfinite(v[c])) return true;
    return false;
  };
  // The glTF-Validator's tolerance for unit length.
  auto non_unit = [](float len) { return !(std::abs(len - 1.0f) <= gltf::kUnitLengthTolerance); };
  std::ptrdiff_t i = first(pos, non_finite);
  if (i >= 0) lc.invalid(ptr + "/attributes/POSITION", "element " + std::to_string(i) + " is not finite");
  if (has_normals && (i = first(nrm, [&](const glm::vec3& n) { return non_finite(n) || non_unit(glm::length(n)); })) >= 0)
    lc.invalid(ptr + "/attributes/NORMAL", "element " + std::to_string(i) + " is not a finite unit vector");
  if (has_uv && (i = first(uv, non_finite)) >= 0)
    lc.invalid(ptr + "/attributes/TEXCOORD_0", "element " + std::to_string(i) + " is not finite");
  if (has_tangents && (i = first(tng, [&](const glm::vec4& t) {
                         return non_finite(t) || non_unit(glm::length(glm::vec3(t))) || (t.w != 1.0f && t.w != -1.0f);
                       })) >= 0)
    lc.invalid(ptr + "/attributes/TANGENT", "element " + std::to_string(i) + " is not a unit xyz with w = +-1");
}

// Strict mode, before anything is built: the accessor data checks of the glTF-Validator that
// concern every accessor, not only vertex attributes: floats must be finite
// (ACCESSOR_INVALID_FLOAT), inverse bind matrices affine (ACCESSOR_INVALID_IBM), rotation keys
// unit quaternions (ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION).
void check_accessor_data(const LoadContext& lc, const tinygltf::Model& model) {
  std::vector<uint8_t> ibm(model.accessors.size(), 0), rotation(model.accessors.size(), 0);
  for (const tinygltf::Skin& skin : model.skins)
    if (skin.inverseBindMatrices >= 0 && skin.inverseBindMatrices < static_cast<int>(ibm.size()))
      ibm[skin.inverseBindMatrices] = 1;
  for (const tinygltf::Animation& anim : model.animations)
    for (const tinygltf::AnimationChannel& ch : anim.channels)
      if (ch.target_path == "rotation" && ch.sampler >= 0 && ch.sampler < static_cast<int>(anim.samplers.size())) {
        const int out = anim.samplers[ch.sampler].output;
        if (out >= 0 && out < static_cast<int>(rotation.size()) && anim.samplers[ch.sampler].interpolation != "CUBICSPLINE")
          rotation[out] = 1;
      }
  for (std::size_t i = 0; i < model.accessors.size(); ++i) {
    const tinygltf::Accessor& a = model.accessors[i];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
    std::size_t stride = 0;
    std::string why;
    const unsigned char* data = accessor_data(model, static_cast<int>(i), stride, why);
    if (data == nullptr) continue;  // reported where it is used
    const int n = tinygltf::GetNumComponentsInType(a.type);
    const std::string ptr = "/accessors/" + std::to_string(i);
    for (std::size_t e = 0; e < a.count; ++e) {
      float v[16];
      std::memcpy(v, data + e * stride, sizeof(float) * static_cast<std::size_t>(std::min(n, 16)));
      for (int c = 0; c < n && c < 16; ++c)
        if (!std::isfinite(v[c])) lc.invalid(ptr, "element " + std::to_string(e) + " is not finite");
      if (ibm[i] && n == 16 && (v[3] != 0.0f || v[7] != 0.0f || v[11] != 0.0f || v[15] != 1.0f))
        lc.invalid(ptr, "inverse bind matrix " + std::to_string(e) + " is not affine (its last row is not 0 0 0 1)");
      if (rotation[i] && n == 4 &&
          !(std::abs(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]) - 1.0f) <= gltf::kUnitLengthTolerance))
        lc.invalid(ptr, "rotation key " + std::to_string(e) + " is not a unit quaternion");
    }
  }
}

// World matrices of the skeleton nodes in their rest pose (parents come first).
std::vector<glm::mat4> rest_world(const std::vector<NodeAsset>& nodes) {
  std::vector<glm::mat4> world(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const glm::mat4 local = trs_matrix(nodes[i].translation, nodes[i].rotation, nodes[i].scale);
    world[i] = nodes[i].parent >= 0 ? world[nodes[i].parent] * local : local;
  }
  return world;
}

// Skinned instances: joint indices checked against their skin (an influence naming a joint the
// skin lacks is dropped and the rest renormalised), and the bounds of each skinned primitive
// set to its rest pose as skinned.
void finish_skinned_instances(SceneAsset& scene, const LoadContext& lc) {
  const std::vector<glm::mat4> world = rest_world(scene.nodes);
  std::vector<uint8_t> done(scene.meshes.size(), 0);
  for (const InstanceAsset& inst : scene.instances) {
    if (inst.skin < 0 || done[inst.mesh]) continue;
    done[inst.mesh] = 1;  // a mesh shared by several skins is checked against the first
    const SkinAsset& skin = scene.skins[inst.skin];
    std::vector<glm::mat4> palette(skin.joints.size());
    for (std::size_t j = 0; j < palette.size(); ++j) palette[j] = world[skin.joints[j]] * skin.inverse_bind[j];
    for (PrimitiveAsset& p : scene.meshes[inst.mesh].primitives) {
      if (p.skin_first < 0) continue;
      std::size_t bad = 0;
      p.bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
      for (uint32_t i = 0; i < p.vertex_count; ++i) {
        SkinVertex& v = scene.skin_vertices[static_cast<std::size_t>(p.skin_first) + i];
        bool dropped = false;
        for (int k = 0; k < 4; ++k)
          if (v.joints[k] >= palette.size()) {
            v.joints[k] = 0;
            v.weights[k] = 0.0f;
            dropped = true;
          }
        if (dropped) {
          ++bad;
          const float sum = v.weights[0] + v.weights[1] + v.weights[2] + v.weights[3];
          v = sum > 0.0f ? SkinVertex{v.joints, v.weights / sum} : SkinVertex{};
        }
        glm::mat4 m(0.0f);
        for (int k = 0; k < 4; ++k) m += v.weights[k] * palette[v.joints[k]];
        const glm::vec3 x = glm::vec3(m * glm::vec4(scene.vertices[p.vertex_offset + i].position, 1.0f));
        p.bounds.min = glm::min(p.bounds.min, x);
        p.bounds.max = glm::max(p.bounds.max, x);
      }
      if (p.vertex_count == 0) p.bounds = Bounds{};
      if (bad)
        lc.invalid("/meshes/" + std::to_string(inst.mesh),
                   "mesh '" + scene.meshes[inst.mesh].name + "': " + std::to_string(bad) + " vertices name joints beyond the " +
                       std::to_string(palette.size()) + " of skin '" + skin.name + "'; those influences were dropped");
    }
  }
}

}  // namespace halogen::render::gltf_detail
