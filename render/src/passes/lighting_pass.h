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
  VkPipeline offscreen_pipeline() const { return pipeline_; }
  VkPipeline external_pipeline() const { return external_pipeline_; }

 private:
  void record(VkCommandBuffer cmd);
  Core& core_;
  OwnedDescriptorSetLayout layout_;  // set 2: RT0
  OwnedPipelineLayout pipeline_layout_;
  OwnedPipeline pipeline_;           // into kOutputFormat
  OwnedPipeline external_pipeline_;  // into RendererDesc::external_format
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace halogen::render
