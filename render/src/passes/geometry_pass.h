// The geometry pass (the talk's "fill the G-buffer": four render targets and D24S8, RT0 started
// as ambient + emissive, the stencil marking decal receivers) and the weapon pass (the
// view-model with its own projection into the first kWeaponDepthEnd of the depth range, so it is
// in front of every world surface and never clips into walls). Both draw DrawParts with the
// geometry pipelines, which this module owns.
#pragma once

#include <functional>

#include "passes/core.h"
#include "passes/prebaked_light.h"

namespace halogen::render {

class GeometryPass : public PassModule {
 public:
  GeometryPass(Core& core, PrebakedLight& prebaked);
  const char* name() const override { return "geometry"; }
  void add(PassContext& pc) override;

  // The geometry pass's pipeline description for a kind of part (static or skinned, single- or
  // double-sided); the forward methods derive theirs from it.
  GraphicsPipelineDesc pipeline_desc(bool skinned, bool double_sided) const;
  // The four kinds' pipelines (out[skinned][double-sided]) from pipeline_desc, each first changed
  // by `edit`: how the forward methods and the transparent pass make theirs.
  void make_variants(OwnedPipeline (&out)[2][2], const std::function<void(GraphicsPipelineDesc&)>& edit) const;
  // Draws `parts` (their DrawData from `first_draw` on) with the geometry pipelines, or the
  // lighting method's (forward single pass); a part with IBL (DrawPart::ibl) with the IBL
  // pipelines (gbuffer_ibl.frag, made the first time a frame needs them). Each writes the
  // stencil: kDecalReceiverStencil unless `receivers` is false or it opts out.
  void draw_parts(VkCommandBuffer cmd, const std::vector<DrawPart>& parts, uint32_t first_draw, bool receivers);
  const PrebakedLight& prebaked() const { return prebaked_; }

 private:
  void record(VkCommandBuffer cmd);
  // The IBL pipeline of a kind of part, with or without the forward single-pass lights.
  VkPipeline ibl_pipeline(bool masked, bool forward, bool skinned, bool double_sided);
  // The lightmap pipeline of a static part (gbuffer_lightmap.*), in the scene's lightmap form.
  VkPipeline lightmap_pipeline(bool masked, bool forward, bool double_sided);
  Core& core_;
  PrebakedLight& prebaked_;
  // [alpha-masked material]: only those pipelines can discard (gbuffer_main.glsl kAlphaMask).
  OwnedPipeline pipeline_[2][2][2];  // [masked][skinned][double-sided]
  OwnedPipeline ibl_pipelines_[2][2][2][2][2];  // [masked][forward lights][SH][skinned][double-sided]
  OwnedPipeline lightmap_pipelines_[2][2][2][2];  // [masked][forward lights][YUV BC3][double-sided]
};

class WeaponPass : public PassModule {
 public:
  WeaponPass(Core& core, GeometryPass& geometry) : core_(core), geometry_(geometry) {}
  const char* name() const override { return "weapon"; }
  void add(PassContext& pc) override;

 private:
  Core& core_;
  GeometryPass& geometry_;
};

}  // namespace halogen::render
