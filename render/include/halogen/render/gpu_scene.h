// GpuScene: a SceneAsset uploaded for drawing: one vertex and one index buffer, textures with
// mip chains, and one descriptor set per material. Frame descriptions name its primitives and
// materials by index. Made by DeferredRenderer::upload(); immutable afterwards.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/lightmap_set.h"
#include "halogen/render/lightmap_texture.h"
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

// A level's lightmaps on the device (GpuScene::lightmaps; docs/RENDERING.md "Lightmaps"): the
// pages as one 2D array image in `format`, and every lightmapped part's per-vertex UVs (vec4: u,
// v, page, 0) in one storage buffer, which the geometry pass's lightmap pipeline reads by
// gl_VertexIndex (a part's UVs belong to an instance, not to its shared primitive).
struct GpuLightmaps {
  LightmapFormat format = LightmapFormat::yuv_bc3;
  Image pages;
  Buffer uvs;
  // Per LightmapSet part: its first vertex in `uvs`, or -1 where it has no per-vertex UVs
  // (LightmapPart::vertex_uv empty: such a part cannot be drawn lightmapped).
  std::vector<int32_t> part_first;
  std::size_t page_bytes = 0;  // on the device
  // Unique per upload in this process: what a descriptor set that names these records (an
  // address could be a later upload's, once these are gone).
  uint64_t id = 0;
};

class GpuScene {
 public:
  GpuScene(const Context& ctx, const SceneAsset& asset, VkDescriptorSetLayout material_layout, VkSampler sampler);

  const Buffer& vertices() const { return vertices_; }
  const Buffer& indices() const { return indices_; }
  const std::vector<GpuPrimitive>& primitives() const { return primitives_; }
  VkDescriptorSet material_set(uint32_t material) const { return material_sets_.at(material); }
  uint32_t material_count() const { return static_cast<uint32_t>(material_sets_.size()); }
  // Unique per upload in this process (an address could be a later upload's).
  uint64_t id() const { return id_; }
  // glTF alphaMode MASK: its fragments below the cutoff are discarded (the geometry pass draws
  // the other materials with pipelines that cannot discard, so their depth test runs early).
  bool material_alpha_masked(uint32_t material) const { return alpha_masked_.at(material) != 0; }

  // Appends one DrawPart per primitive of every instance in `asset`, placed by `transform`.
  // `asset` must be the one this GpuScene was made from.
  void append_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out) const;

  // The lightmaps (DrawPart::lightmap indexes their parts), or nullptr: uploaded with the scene
  // (DeferredRenderer::upload) from the level's LightmapSet.
  const GpuLightmaps* lightmaps() const { return lightmaps_.pages ? &lightmaps_ : nullptr; }
  void upload_lightmaps(const Context& ctx, const LightmapSet& set, LightmapFormat format);

 private:
  Buffer vertices_;
  Buffer indices_;
  Buffer materials_;  // MaterialData array, one aligned slot per material
  std::vector<Image> textures_;  // the asset's, then white and flat-normal defaults
  std::vector<GpuPrimitive> primitives_;
  std::vector<uint32_t> mesh_first_primitive_;
  OwnedDescriptorPool pool_;
  std::vector<VkDescriptorSet> material_sets_;
  std::vector<uint8_t> alpha_masked_;  // per material
  uint64_t id_ = 0;
  GpuLightmaps lightmaps_;
};

}  // namespace halogen::render
