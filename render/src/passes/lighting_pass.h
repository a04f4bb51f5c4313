// The lighting pass (the talk's "shade lit pixels"): one render pass instance over RT0 with the
// depth read-only and the stencil cleared, in which the sky and the sun draw first, then the
// lighting method's local lights (stencil volumes or full-screen passes), all additive into RT0.
// The output pass: RT0 decoded from [0..2] to the display image, or a G-buffer debug view.
#pragma once

#include "passes/local_lighting.h"
#include "passes/sun.h"

namespace halogen::render {

class LightingPass : public PassModule {
 public:
  LightingPass(Core& core, Sun& sun) : core_(core), sun_(sun) {}
  const char* name() const override { return "lighting"; }
  void add(PassContext& pc) override;

 private:
  Core& core_;
  Sun& sun_;
};

class OutputPass : public PassModule {
 public:
  explicit OutputPass(Core& core);
  const char* name() const override { return "output"; }
  void add(PassContext& pc) override;
  // The RT0 binding, after the targets are made again.
  void write_target_descriptors();
  bool has_external_format() const { return core_.desc.external_format != VK_FORMAT_UNDEFINED; }

 private:
  void record(VkCommandBuffer cmd);
  // The pipeline of one view into the offscreen (kOutputFormat) or the caller's image
  // (RendererDesc::external_format). The view is a specialization constant, not a push
  // constant: lavapipe ran every case of output.frag's switch for every pixel (152 ms at
  // 1280x720 against 28 ms for the same decode in the post pass). The final image's two are
  // made with the pass (multisampled, also those resolving after the tone map); a debug view's
  // the first time it is shown.
  VkPipeline pipeline(GBufferView view, bool offscreen, bool after_tone_map);
  Core& core_;
  OwnedDescriptorSetLayout layout_;  // set 2: RT0's resolve, and multisampled its samples
  OwnedPipelineLayout pipeline_layout_;
  std::array<std::array<OwnedPipeline, static_cast<std::size_t>(GBufferView::count)>, 2> pipelines_;  // [offscreen]
  std::array<OwnedPipeline, 2> after_tone_map_;  // [offscreen] multisampled: the final image from RT0's samples
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace halogen::render
