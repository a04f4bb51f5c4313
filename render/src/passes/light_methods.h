// The lighting methods (local_lighting.h) and their own passes. The talk's stencil volumes and
// the full-screen baseline shade inside the lighting pass; the tiled compute method and the
// forward multi-pass add a pass each (tiled_lights, forward_lights), the talk's method adds
// light_query ("determine lit pixels"); the forward single pass swaps the geometry pass's
// pipelines.
#pragma once

#include "passes/geometry_pass.h"
#include "passes/light_list.h"
#include "passes/local_lighting.h"
#include "passes/shadow_maps.h"

namespace halogen::render {

// The sphere and cone meshes light volumes are drawn with, and the push-constant draw of one.
class VolumeMeshes {
 public:
  explicit VolumeMeshes(Core& core);
  // Binds the volume vertex and index buffers and the lighting sets.
  void bind(VkCommandBuffer cmd) const;
  void draw(VkCommandBuffer cmd, const LightDraw& ld) const;

 private:
  Core& core_;
  Buffer vertices_;
  Buffer indices_;
  uint32_t sphere_index_count_ = 0;
  uint32_t cone_first_index_ = 0;
  uint32_t cone_index_count_ = 0;
  int32_t cone_vertex_offset_ = 0;
};

// The talk's method. Pass 1 (light_query), "determine lit pixels": per light, mark the stencil
// with its back faces (depth GREATER), then count the pixels inside the volume with an
// occlusion query over its front faces. Pass 2 (inside lighting), "shade lit pixels": per light
// under conditional rendering (the device skips the draws of lights whose query found nothing;
// LightStats' pipeline-statistics counts show what it ran): its
// shadow map if it casts ("if light contributes to screen: render shadow map"), re-mark, shade
// the marked pixels only; a light reaching the weapon again over the weapon's pixels.
class StencilVolumes : public LocalLighting {
 public:
  StencilVolumes(Core& core, LightList& list, ShadowMaps& shadows, VolumeMeshes& volumes);
  LightingMethod kind() const override { return LightingMethod::stencil_volumes; }
  bool shadow_maps() const override { return true; }
  bool weapon_lights() const override { return true; }
  void prepare() override;
  bool shades_in_lighting_pass() const override { return !core_.frame.volume_lights.empty(); }
  void declare_lighting(PassBuilder& b) override;
  void record_lighting(VkCommandBuffer cmd) override;
  void read_results(FrameStats& stats) override;

  // Resets the occlusion queries (outside any render pass, before the frame's passes).
  void reset_queries(VkCommandBuffer cmd) const;
  PassModule& query_pass() { return query_pass_; }
  VkBuffer predicates() const { return per_frame_->predicates.handle(); }

 private:
  class QueryPass : public PassModule {
   public:
    explicit QueryPass(StencilVolumes& method) : m_(method) {}
    const char* name() const override { return "light_query"; }
    void add(PassContext& pc) override;

   private:
    StencilVolumes& m_;
  };
  bool conditional() const;  // shading and shadow maps are predicated on the query
  void record_query(VkCommandBuffer cmd);

  Core& core_;
  LightList& list_;
  ShadowMaps& shadows_;
  VolumeMeshes& volumes_;
  QueryPass query_pass_{*this};
  OwnedPipeline mark_;              // in the query pass (depth-stencil only)
  OwnedPipeline mark_in_lighting_;  // in the lighting pass (RT0 attached, not written)
  OwnedPipeline query_[3];          // [VolumeMode]
  RatePipelines shade_[3];  // [VolumeMode] (Core::make_rate_pipelines)
  struct PerFrameData {
    OwnedQueryPool occlusion;  // [k]: light k's lit samples; multisampled [capacity + k]: those it shaded per sample
    uint32_t capacity = 0;
    Buffer predicates;  // one uint32 per light: its query result, read by conditional rendering
    bool ran_query = false;
    bool conditional = false;  // the shading was predicated on the queries
    std::vector<uint32_t> lights;  // query k's light (FrameState::volume_lights when recorded)
    OwnedQueryPool statistics;  // pipeline statistics: [i] light i's shading, [capacity + i] its shadow map
    bool observed = false;      // the lighting pass recorded them this frame
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

// The baseline the talk beats: per light a full-screen pass (no volume, stencil, query or
// conditional rendering), its shadow map first.
class FullScreenLights : public LocalLighting {
 public:
  FullScreenLights(Core& core, ShadowMaps& shadows, VolumeMeshes& volumes);
  LightingMethod kind() const override { return LightingMethod::full_screen; }
  bool shadow_maps() const override { return true; }
  bool shades_in_lighting_pass() const override { return core_.frame.light_count > 0; }
  void record_lighting(VkCommandBuffer cmd) override;

 private:
  Core& core_;
  ShadowMaps& shadows_;
  VolumeMeshes& volumes_;
  RatePipelines pipeline_;
};

// The modern answer: one pass of two compute dispatches after the lighting pass (an invocation
// per 16x16 tile culls the lights against the box of the tile's pixels, then 8x8 workgroups
// shade each pixel with its tile's lights, the G-buffer read once), adding into RT0 as a
// storage image.
class TiledLights : public LocalLighting {
 public:
  explicit TiledLights(Core& core);
  LightingMethod kind() const override { return LightingMethod::tiled; }
  void ensure_pipelines() override;
  void prepare() override;
  // Its set's G-buffer bindings, after the targets are made again.
  void write_target_descriptors();
  // FrameStats::tiled_pixel_lights of the slot's frame, once it has finished.
  void read_results(FrameStats& stats) override;
  PassModule& pass() { return pass_; }

 private:
  class Pass : public PassModule {
   public:
    explicit Pass(TiledLights& method) : m_(method) {}
    const char* name() const override { return "tiled_lights"; }
    void add(PassContext& pc) override;

   private:
    TiledLights& m_;
  };
  void record(VkCommandBuffer cmd);

  Core& core_;
  Pass pass_{*this};
  OwnedDescriptorSetLayout layout_;  // RT1, RT2, RT3, depth, RT0 as storage, tile masks, a light window
  OwnedPipelineLayout pipeline_layout_;
  OwnedPipeline cull_;   // per tile: its lights' bit mask
  OwnedPipeline shade_;  // per pixel: shade the tile's lights
  struct PerFrameData {
    VkDescriptorSet set = VK_NULL_HANDLE;  // set 1
    Buffer tile_masks;
    VkDeviceSize tile_mask_capacity = 0;
    VkBuffer light_window_of = VK_NULL_HANDLE;  // the local light buffer its window binding names
    Buffer evaluations;  // host-visible: the shading's light evaluations (tiled_common.glsl)
    bool ran = false;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

// Per frame stencil volumes for every light, or (RendererSettings::adaptive_tiled_above) the
// shadowed lights through volumes and the rest through the tiled pass: the renderer's
// route_lights() makes the split (FrameState::volume_lights, tiled_lights), and this method runs
// the two over their shares. The lighting pass's volumes keep the talk's per-light shadow maps;
// the tiled pass sums the many small lights in float and writes RT0 once.
class AdaptiveLighting : public LocalLighting {
 public:
  AdaptiveLighting(StencilVolumes& volumes, TiledLights& tiled) : volumes_(volumes), tiled_(tiled) {}
  LightingMethod kind() const override { return LightingMethod::adaptive; }
  void ensure_pipelines() override { tiled_.ensure_pipelines(); }
  bool shadow_maps() const override { return true; }
  bool weapon_lights() const override { return true; }
  void prepare() override { tiled_.prepare(); }  // the volumes' prepare runs every frame anyway
  bool shades_in_lighting_pass() const override { return volumes_.shades_in_lighting_pass(); }
  void declare_lighting(PassBuilder& b) override { volumes_.declare_lighting(b); }
  void record_lighting(VkCommandBuffer cmd) override { volumes_.record_lighting(cmd); }

 private:
  StencilVolumes& volumes_;
  TiledLights& tiled_;
};

// The forward methods' light lists: which lights reach each draw (the world's parts, then the
// weapon's), a light's sphere against the part's world-space box; for the multi-pass, the same
// pairs by light.
class ForwardLists {
 public:
  explicit ForwardLists(Core& core);
  // Builds them for the frame and uploads the per-draw lists (set 0, binding 3); returns the
  // number of pairs.
  uint32_t build();
  // No pairs this frame (no light or no geometry).
  uint32_t clear() {
    light_draw_list_.clear();
    return 0;
  }
  // forward_multi_pass: light l's draws are draws()[first(l) .. first(l + 1)).
  uint32_t first(uint32_t light) const { return light_first_draw_[light]; }
  const std::vector<uint32_t>& draws() const { return light_draw_list_; }

 private:
  Core& core_;
  struct PerFrameData {
    Buffer buffer;  // the per-draw lists (set 0, binding 3)
    VkDeviceSize capacity = 0;  // bytes
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
  // Per draw: [2d] first entry, [2d + 1] count; the lists follow.
  std::vector<uint32_t> lists_;
  std::vector<uint32_t> per_light_;  // each light's pair count, then its first pair
  std::vector<uint32_t> light_first_draw_;
  std::vector<uint32_t> light_draw_list_;
};

// The geometry pass shades, per object, every light whose sphere reaches the object's bounds,
// in one loop (the G-buffer is still written for the sun, decals and debug views).
class ForwardSinglePass : public LocalLighting {
 public:
  ForwardSinglePass(Core& core, GeometryPass& geometry, ForwardLists& lists);
  LightingMethod kind() const override { return LightingMethod::forward_single_pass; }
  void ensure_pipelines() override;
  void prepare() override;
  VkPipeline geometry_pipeline(bool skinned, bool double_sided) const override;

 private:
  Core& core_;
  GeometryPass& geometry_;
  ForwardLists& lists_;
  OwnedPipeline pipelines_[2][2];  // [skinned][double-sided]
};

// After the geometry pass, each object is drawn again per light that reaches it, depth EQUAL,
// added into the accumulation (the forward_lights pass).
class ForwardMultiPass : public LocalLighting {
 public:
  ForwardMultiPass(Core& core, GeometryPass& geometry, ForwardLists& lists);
  LightingMethod kind() const override { return LightingMethod::forward_multi_pass; }
  void ensure_pipelines() override;
  void prepare() override;
  PassModule& pass() { return pass_; }

 private:
  class Pass : public PassModule {
   public:
    explicit Pass(ForwardMultiPass& method) : m_(method) {}
    const char* name() const override { return "forward_lights"; }
    void add(PassContext& pc) override;

   private:
    ForwardMultiPass& m_;
  };
  void record(VkCommandBuffer cmd);

  Core& core_;
  GeometryPass& geometry_;
  ForwardLists& lists_;
  Pass pass_{*this};
  OwnedPipelineLayout layout_;  // the geometry sets + the light's index
  OwnedPipeline pipelines_[2][2];
};

}  // namespace halogen::render
