// Linear-blend skinning: the kernel the skinning jobs run over vertex ranges (spans in, spans
// out, like the talk's SPU skinning jobs), and SkinnedModel, one skinned glTF mesh prepared
// for it (its rest vertices and influences gathered into one contiguous stream, in the order
// its primitives' skinned vertices are written out each frame). AnimationSystem
// (animation_system.h) splits every entity's stream into jobs; extraction hands the output to
// the renderer (FrameDescription::skinned_vertices).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/scene_asset.h"

namespace halogen::gameplay {

// out[i] = rest[i] under M = sum_k weights[k] * palette[joints[k]] (the four influences of
// influences[i]): position by M (affine), normal by M's cofactor matrix (det(M) * M^-T, so
// non-uniform scale keeps normals perpendicular; the sign follows det(M)) and tangent.xyz by
// M, both renormalised; uv and the tangent's bitangent sign are copied. Every joint index must
// be below palette.size() (SkinnedModel checks this once). Spans must have the same size.
// Returns the bounds of the output positions (empty bounds are +inf/-inf).
// Each vertex depends only on its own inputs, so any split of the range gives the same bits.
render::Bounds skin_vertices(std::span<const render::Vertex> rest, std::span<const render::SkinVertex> influences,
                             std::span<const glm::mat4> palette, std::span<render::Vertex> out);

constexpr uint32_t kNotSkinned = UINT32_MAX;

struct SkinnedModel {
  const render::SceneAsset* asset = nullptr;  // nodes, skins, clips; must outlive the model
  uint32_t skin = 0;                          // index into asset->skins
  uint32_t mesh = 0;
  // GpuScene/DrawTree index of the mesh's first primitive (render::primitive_offsets()).
  uint32_t first_primitive = 0;
  // Per primitive of the mesh: its first vertex in the skinned stream, or kNotSkinned for a
  // primitive without influences (drawn from the scene's vertex buffer).
  std::vector<uint32_t> primitive_vertex_offsets;
  std::vector<render::Vertex> rest;               // the skinned primitives' vertices, in order
  std::vector<render::SkinVertex> influences;     // parallel to `rest`
  uint32_t joint_count = 0;
  render::Bounds rest_bounds;  // of the rest pose as skinned (the union of the primitives' bounds)
};

// Prepares skinned instance `instance` of `asset` (InstanceAsset::skin >= 0). Throws
// std::invalid_argument naming the problem if the instance is not skinned or an influence names
// a joint its skin does not have.
SkinnedModel make_skinned_model(const render::SceneAsset& asset, uint32_t instance);

}  // namespace halogen::gameplay
