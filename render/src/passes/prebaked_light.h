// Pre-baked light at run time (issue 21; docs/RENDERING.md "Pre-baked light"): what the geometry
// pass's IBL pipelines read, set 2 of their layout. Per frame slot:
//   - the IBL atlas: every object's 8x8 map (FrameDescription::ibl_maps, made by extraction's
//     IBL job) as a tile of one sRGB RGBA8 image, HALOGEN_IBL_ATLAS_TILES_PER_ROW tiles to a
//     row, copied from the slot's staging buffer by the "ibl_upload" pass;
//   - the maps' nine SH coefficients (FrameDescription::ibl_sh), for RendererSettings::ibl_map
//     false, where the shader evaluates them per pixel and no atlas is uploaded;
//   - per draw of the geometry, weapon and transparent passes, its map (DrawPart::ibl) and
//     where its lightmap UVs start (DrawPart::lightmap);
//   - the scene's lightmap pages and UVs (GpuScene::lightmaps), named by the set.
// A frame without IBL or lightmapped parts records no upload and binds no set; a slot's atlas is
// made the first time a frame needs the set and grows (by whole rows of tiles) when a frame needs
// more.
#pragma once

#include "passes/core.h"

namespace halogen::render {

class PrebakedLight : public PassModule {
 public:
  explicit PrebakedLight(Core& core);
  const char* name() const override { return "ibl_upload"; }
  // Per frame, before recording (the slot is free): the staging texels, the coefficients and
  // the per-draw indices.
  void prepare(const FrameDescription& frame, const GpuScene& scene, const RendererSettings& settings);
  void add(PassContext& pc) override;
  // This frame draws parts with IBL; their pipelines evaluate the coefficients (sh) or read the
  // atlas, whose graph resource `atlas()` a pass sampling it declares.
  bool active() const { return maps_ > 0; }
  // This frame draws lightmapped parts (the set is bound for them too).
  bool lightmaps() const { return lightmapped_; }
  LightmapFormat lightmap_format() const { return format_; }
  bool sh() const { return sh_; }
  ResourceId atlas() const { return atlas_id_; }
  VkPipelineLayout pipeline_layout() const { return pipeline_layout_; }
  // Binds the slot's set as set 2 of pipeline_layout().
  void bind(VkCommandBuffer cmd) const;
  // The set's layout, and binding it as set `index` of another pass's layout that has it there
  // (the transparent pass's IBL pipelines: HALOGEN_SET_TRANSPARENT_PREBAKED).
  VkDescriptorSetLayout set_layout() const { return layout_; }
  void bind(VkCommandBuffer cmd, VkPipelineLayout layout, uint32_t index) const;

 private:
  struct Slot {
    Image atlas;
    uint32_t rows = 0;  // of tiles the atlas holds
    Buffer staging;     // the atlas's texels, row-major, as the copy reads them
    Buffer sh;          // vec4 x 9 per map
    VkDeviceSize sh_capacity = 0;
    Buffer draws;       // uvec2 per draw
    VkDeviceSize draws_capacity = 0;
    VkDescriptorSet set = VK_NULL_HANDLE;
    uint64_t named = 0;  // GpuLightmaps::id of what the set's bindings 3 and 4 name (0: the placeholders)
  };
  void make_atlas(Slot& slot, uint32_t rows);
  void name_lightmaps(Slot& slot, const GpuLightmaps* lightmaps);

  Core& core_;
  OwnedDescriptorSetLayout layout_;
  OwnedPipelineLayout pipeline_layout_;  // frame, material, prebaked
  OwnedDescriptorPool pool_;
  OwnedSampler sampler_;
  PerFrame<Slot> slots_{core_.slot};
  uint32_t maps_ = 0;   // this frame's
  bool sh_ = false;
  bool lightmapped_ = false;
  LightmapFormat format_ = LightmapFormat::yuv_bc3;
  // What bindings 3 and 4 name while the scene has no lightmaps: a 1x1 page and one UV.
  Image no_pages_;
  Buffer no_uvs_;
  ResourceId atlas_id_ = 0;
};

}  // namespace halogen::render
