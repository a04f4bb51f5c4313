// What gltf_loader.cpp and gltf_skins.cpp share: the load's context (warnings, strict or lenient)
// and reading accessors with every bound checked. Private to render/data.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <tiny_gltf.h>

#include "halogen/render/error.h"
#include "halogen/render/log.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render::gltf_detail {

struct LoadContext {
  std::string file;
  std::vector<std::string>* warnings;
  bool lenient = false;
  void warn(const std::string& what) const {
    warnings->push_back(file + ": " + what);
    HALOGEN_LOG_WARN("%s: %s", file.c_str(), what.c_str());
  }
  // What the glTF-Validator calls an error: refused in strict mode, a warning (and the part
  // dropped by the caller) in lenient mode.
  void invalid(const std::string& pointer, const std::string& what) const {
    if (!lenient) throw Error("glTF '" + file + "': " + pointer + ": " + what);
    warn(pointer + ": " + what);
  }
};

std::size_t component_size(int type);
float read_component(const unsigned char* p, int type, bool normalized);
// The first byte of accessor `index` and its stride, or nullptr with `why` (every bound checked,
// overflow-safe).
const unsigned char* accessor_data(const tinygltf::Model& model, int index, std::size_t& stride, std::string& why);

// Reads a float vector accessor of N components into `out`. Returns false with `why` on
// any mismatch (wrong type, out of range).
template <int N>
bool read_floats(const tinygltf::Model& model, int index, std::vector<glm::vec<N, float>>& out, std::string& why) {
  std::size_t stride = 0;
  const unsigned char* data = accessor_data(model, index, stride, why);
  if (!data) return false;
  const tinygltf::Accessor& a = model.accessors[index];
  if (tinygltf::GetNumComponentsInType(a.type) != N) {
    why = "accessor " + std::to_string(index) + " has " + std::to_string(tinygltf::GetNumComponentsInType(a.type)) +
          " components, expected " + std::to_string(N);
    return false;
  }
  const std::size_t cs = component_size(a.componentType);
  out.resize(a.count);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < N; ++c) out[i][c] = read_component(data + i * stride + c * cs, a.componentType, a.normalized);
  return true;
}

// Skinned vertices (gltf_skins.cpp), for the primitives load_gltf reads.
struct InfluenceStats {
  std::size_t zero_weight = 0;  // bound to joint 0 instead
  std::size_t over_four = 0;    // more than four non-zero influences: the four largest kept
};
// Up to eight (joint, weight) pairs -> the four largest weights, renormalised to sum 1.
SkinVertex make_skin_vertex(const float* joints, const float* weights, int n, InfluenceStats& stats);
// Reads a JOINTS_n / WEIGHTS_n pair of `count` vertices as floats (joints are exact integers).
bool read_influence_set(const tinygltf::Model& model, int joints, int weights, std::size_t count,
                        std::vector<glm::vec4>& j, std::vector<glm::vec4>& w, std::string& why);
// What the glTF-Validator checks in the vertex data Halogen reads: refused in strict mode.
void check_vertex_data(const LoadContext& lc, const std::string& ptr, const std::vector<glm::vec3>& pos,
                       const std::vector<glm::vec3>& nrm, const std::vector<glm::vec2>& uv,
                       const std::vector<glm::vec4>& tng, bool has_normals, bool has_uv, bool has_tangents);

// gltf_skins.cpp: skins and animations flattened into `scene`, the skinned instances finished,
// and (strict mode) the accessor data checked.
std::vector<int32_t> load_skins(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc);
void load_animations(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc);
void check_accessor_data(const LoadContext& lc, const tinygltf::Model& model);
void finish_skinned_instances(SceneAsset& scene, const LoadContext& lc);

}  // namespace halogen::render::gltf_detail
