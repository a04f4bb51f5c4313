// GpuScene: a SceneAsset uploaded for drawing: one vertex and one index buffer, textures with
// mip chains, and one descriptor set per material. Frame descriptions name its primitives and
// materials by index. Made by DeferredRenderer::upload(); immutable afterwards.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

class Context;

struct GpuPrimitive {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  int32_t vertex_offset = 0;
  uint32_t material = 0;
  Bounds bounds;
  uint32_t vertex_count = 0;  // what a skinned draw of it reads from the frame's skinned vertices
};

class GpuScene {
 public:
  GpuScene(const Context& ctx, const SceneAsset& asset, VkDescriptorSetLayout material_layout, VkSampler sampler);

  const Buffer& vertices() const { return vertices_; }
  const Buffer& indices() const { return indices_; }
  const std::vector<GpuPrimitive>& primitives() const { return primitives_; }
  VkDescriptorSet material_set(uint32_t material) const { return material_sets_.at(material); }
  uint32_t material_count() const { return static_cast<uint32_t>(material_sets_.size()); }

  // Appends one DrawPart per primitive of every instance in `asset`, placed by `transform`.
  // `asset` must be the one this GpuScene was made from.
  void append_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out) const;

 private:
  Buffer vertices_;
  Buffer indices_;
  Buffer materials_;  // MaterialData array, one aligned slot per material
  std::vector<Image> textures_;  // the asset's, then white and flat-normal defaults
  std::vector<GpuPrimitive> primitives_;
  std::vector<uint32_t> mesh_first_primitive_;
  OwnedDescriptorPool pool_;
  std::vector<VkDescriptorSet> material_sets_;
};

}  // namespace halogen::render
