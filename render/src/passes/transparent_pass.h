// The forward pass for transparents (the talk: "single pass solution, shader has four
// uberlights, no shadows"): FrameDescription::transparent, back to front as extraction sorted
// it, over RT0 after the lighting, depth tested against the opaque world and the weapon and
// never written. Each part is lit by its four lights (TransparentPart::lights), the frame's
// first sun (unshadowed as in the talk, or with its cascades where RendererSettings::
// transparent_sun_shadow asks: set 3 is then the lighting set) and its pre-baked light: the
// ambient term (transparent.frag), or where extraction gave its object an IBL map
// (DrawPart::ibl) that map from PrebakedLight's atlas, or its nine coefficients
// (transparent_ibl.frag, PrebakedLight's set as set 4: pipelines and a layout of their own, not a
// branch). A frame without transparents records nothing.
#pragma once

#include "passes/core.h"
#include "passes/geometry_pass.h"

namespace halogen::render {

class TransparentPass : public PassModule {
 public:
  TransparentPass(Core& core, GeometryPass& geometry);
  const char* name() const override { return "transparent"; }
  void add(PassContext& pc) override;
  // Per frame, before recording: the frame's lights (LightList's LocalLightData, frame order)
  // into the slot's buffer.
  void write_lights();

 private:
  void record(VkCommandBuffer cmd);
  // The settings ask for the sun's shadow and the frame's first sun has cascades.
  bool sun_shadowed() const;
  // This frame's parts with an IBL map are drawn with it (the frame has maps, PrebakedLight
  // holds them).
  bool ibl() const;
  Core& core_;
  GeometryPass& geometry_;
  OwnedDescriptorSetLayout layout_;  // set 2: LocalLightData of the frame's lights
  OwnedPipelineLayout pipeline_layout_;
  OwnedPipelineLayout ibl_pipeline_layout_;  // the same sets, then PrebakedLight's as set 4
  // [pre-baked light: ambient, IBL map, IBL coefficients][sun shadow][skinned][double-sided],
  // each made the first time a frame draws with it.
  OwnedPipeline pipelines_[3][2][2][2];
  struct PerFrameData {
    VkDescriptorSet set = VK_NULL_HANDLE;
    Buffer lights;
    VkDeviceSize capacity = 0;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

}  // namespace halogen::render
