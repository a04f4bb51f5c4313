// MSAA's own passes (RendererDesc::samples above 1; docs/RENDERING.md "MSAA"). None exists at
// one sample (the frame's graph is then the same as without MSAA).
//   gbuffer_resolve       after the decals: RT1-3 and depth, sample 0 (an average of octahedral
//                         normals or of depths across an edge is neither surface's), into the
//                         1x images post-processing, the particles' depth reads and the
//                         readbacks see
//   msaa_edges            then: the stencil's edge bit on the pixels whose samples differ (the
//                         light passes shade those per sample, the rest once); counted
//   accumulation_resolve  after everything that adds light: RT0, the mean of its samples (its
//                         encoding is linear in the light, and sRGB texels read back linear)
#pragma once

#include "passes/core.h"

namespace halogen::render {

class GBufferResolvePass : public PassModule {
 public:
  explicit GBufferResolvePass(Core& core);
  const char* name() const override { return "gbuffer_resolve"; }
  void add(PassContext& pc) override;

 private:
  void record(VkCommandBuffer cmd) const;
  Core& core_;
  OwnedPipeline pipeline_;
};

class EdgePass : public PassModule {
 public:
  explicit EdgePass(Core& core);
  const char* name() const override { return "msaa_edges"; }
  void add(PassContext& pc) override;
  // The edge pixels the slot's frame marked (FrameStats::msaa_edge_pixels).
  void read_results(FrameStats& stats) const;

 private:
  void record(VkCommandBuffer cmd);
  Core& core_;
  OwnedPipeline pipeline_;
  struct PerFrameData {
    OwnedQueryPool query;  // occlusion: the samples marked
    bool ran = false;
    double pixels = 0.0;  // the frame's
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

class AccumulationResolvePass : public PassModule {
 public:
  explicit AccumulationResolvePass(Core& core);
  const char* name() const override { return "accumulation_resolve"; }
  void add(PassContext& pc) override;
  // The multisampled RT0 binding, after the targets are made again.
  void write_target_descriptors();

 private:
  void record(VkCommandBuffer cmd) const;
  Core& core_;
  OwnedDescriptorSetLayout layout_;  // set 1: the multisampled RT0
  OwnedPipelineLayout pipeline_layout_;
  OwnedPipeline pipeline_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace halogen::render
