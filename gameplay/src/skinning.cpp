// See skinning.h.
#include "halogen/gameplay/skinning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "halogen/render/draw_tree.h"

namespace halogen::gameplay {

render::Bounds skin_vertices(std::span<const render::Vertex> rest, std::span<const render::SkinVertex> influences,
                             std::span<const glm::mat4> palette, std::span<render::Vertex> out) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  const std::size_t n = std::min({rest.size(), influences.size(), out.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const render::SkinVertex& s = influences[i];
    // The blended affine matrix, as four columns (the fourth row of an affine palette is 0 0 0 1).
    glm::vec3 c0(0.0f), c1(0.0f), c2(0.0f), c3(0.0f);
    for (int k = 0; k < 4; ++k) {
      const glm::mat4& m = palette[s.joints[k]];
      const float w = s.weights[k];
      c0 += w * glm::vec3(m[0]);
      c1 += w * glm::vec3(m[1]);
      c2 += w * glm::vec3(m[2]);
      c3 += w * glm::vec3(m[3]);
    }
    const render::Vertex& v = rest[i];
    render::Vertex& o = out[i];
    o.position = c0 * v.position.x + c1 * v.position.y + c2 * v.position.z + c3;
    // Cofactor columns: c1 x c2, c2 x c0, c0 x c1 (= det * inverse transpose).
    const glm::vec3 k0 = glm::cross(c1, c2), k1 = glm::cross(c2, c0), k2 = glm::cross(c0, c1);
    const float det_sign = glm::dot(c0, k0) < 0.0f ? -1.0f : 1.0f;
    glm::vec3 nrm = (k0 * v.normal.x + k1 * v.normal.y + k2 * v.normal.z) * det_sign;
    // One division per vector, not three (the compiler may not rewrite x / s without fast-math).
    const float nl = glm::dot(nrm, nrm);
    nrm = nl > 1e-30f ? nrm * (1.0f / std::sqrt(nl)) : v.normal;
    glm::vec3 tan = c0 * v.tangent.x + c1 * v.tangent.y + c2 * v.tangent.z;
    const float tl = glm::dot(tan, tan);
    tan = tl > 1e-30f ? tan * (1.0f / std::sqrt(tl)) : glm::vec3(v.tangent);
    o.normal = nrm;
    o.tangent = glm::vec4(tan, v.tangent.w);
    o.uv = v.uv;
    lo = glm::min(lo, o.position);
    hi = glm::max(hi, o.position);
  }
  return {lo, hi};
}

SkinnedModel make_skinned_model(const render::SceneAsset& asset, uint32_t instance) {
  if (instance >= asset.instances.size())
    throw std::invalid_argument(asset.source + ": instance " + std::to_string(instance) + " of " +
                                std::to_string(asset.instances.size()));
  const render::InstanceAsset& inst = asset.instances[instance];
  if (inst.skin < 0 || static_cast<std::size_t>(inst.skin) >= asset.skins.size())
    throw std::invalid_argument(asset.source + ": instance " + std::to_string(instance) + " is not skinned");
  SkinnedModel model;
  model.asset = &asset;
  model.skin = static_cast<uint32_t>(inst.skin);
  model.mesh = inst.mesh;
  model.first_primitive = render::primitive_offsets(asset)[inst.mesh];
  model.joint_count = static_cast<uint32_t>(asset.skins[model.skin].joints.size());
  model.rest_bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (const render::PrimitiveAsset& p : asset.meshes.at(inst.mesh).primitives) {
    if (p.skin_first < 0) {
      model.primitive_vertex_offsets.push_back(kNotSkinned);
      continue;
    }
    model.primitive_vertex_offsets.push_back(static_cast<uint32_t>(model.rest.size()));
    for (uint32_t i = 0; i < p.vertex_count; ++i) {
      const render::SkinVertex& s = asset.skin_vertices.at(static_cast<std::size_t>(p.skin_first) + i);
      for (int k = 0; k < 4; ++k)
        if (s.joints[k] >= model.joint_count)
          throw std::invalid_argument(asset.source + ": mesh '" + asset.meshes[inst.mesh].name + "' vertex " +
                                      std::to_string(i) + " names joint " + std::to_string(s.joints[k]) + " of " +
                                      std::to_string(model.joint_count));
      model.rest.push_back(asset.vertices.at(static_cast<std::size_t>(p.vertex_offset) + i));
      model.influences.push_back(s);
    }
    model.rest_bounds.min = glm::min(model.rest_bounds.min, p.bounds.min);
    model.rest_bounds.max = glm::max(model.rest_bounds.max, p.bounds.max);
  }
  if (model.rest.empty()) throw std::invalid_argument(asset.source + ": instance " + std::to_string(instance) +
                                                      "'s mesh has no skinned primitive");
  return model;
}

}  // namespace halogen::gameplay
