// The particle pass (issue 22; docs/RENDERING.md "Particles"): FrameDescription::particles, the
// quads extraction generated and lit per vertex, after the transparent pass, with premultiplied
// alpha (an additive particle is one of zero coverage), batch after batch as extraction sorted
// them. RendererSettings::particle_resolution decides where they are drawn:
//   1      "particles" draws into RT0, depth tested (read-only) against the world, and faded
//          where it meets it (soft edges) by sampling the same depth.
//   2, 4   the talk's "lower resolution rendering for fill-rate intensive effects", three passes:
//          "particle_depth"      the depth's farthest view depth per 2x2 or 4x4 block (R32F)
//          "particles"           the quads into an RGBA16F target of that size (light, and the
//                                transmittance in alpha), tested and faded against that depth
//          "particle_composite"  over RT0 at full size: per pixel the four low-resolution
//                                texels around it, bilinear where their depths agree with the
//                                pixel's, else the one nearest in depth (a depth-aware upsample)
// The low-resolution passes draw only inside the screen rectangle that holds every batch's
// bounds (ParticleBatch::bounds_min/max). A frame without particles records none of these, and
// the low-resolution targets are made the first time a frame asks for that size.
#pragma once

#include <array>

#include "passes/core.h"

namespace halogen::render {

class ParticlePass : public PassModule {
 public:
  explicit ParticlePass(Core& core);
  const char* name() const override { return "particles"; }
  // Per frame, before recording (the slot is free): checks the settings, copies the frame's
  // vertices into the slot's buffer and grows its index pattern, and makes the low-resolution
  // targets this frame needs.
  void prepare(const FrameDescription& frame, const RendererSettings& settings);
  void add(PassContext& pc) override;
  // After the targets change (the device is idle): the low-resolution targets go (made again
  // at the new size when asked for).
  void drop_targets();

 private:
  struct LowRes {
    uint32_t w = 0, h = 0;
    Image depth;  // R32F view depth, farthest per block
    Image light;  // RGBA16F premultiplied light, transmittance
    VkDescriptorSet set = VK_NULL_HANDLE;  // atlas, depth, light
  };
  LowRes& low(uint32_t scale) { return low_[scale == 4 ? 1 : 0]; }
  void make_low_res(LowRes& l, uint32_t scale);
  void record(VkCommandBuffer cmd, uint32_t scale);
  void record_depth(VkCommandBuffer cmd, uint32_t scale);
  void record_composite(VkCommandBuffer cmd, uint32_t scale);
  // A full-screen triangle with `pso`, the low-resolution set and the scale, ending the render
  // pass instance the caller began.
  void draw_fullscreen(VkCommandBuffer cmd, VkPipeline pso, uint32_t scale);
  VkPipeline fullscreen(OwnedPipeline& pso, const char* fragment, VkFormat format,
                        const VkPipelineColorBlendAttachmentState* blend,
                        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);

  Core& core_;
  uint32_t scale_ = 1;  // this frame's particle_resolution
  // The low-resolution passes' rectangles: the batches' screen bounds at full and low size.
  VkRect2D rect_{}, low_rect_{};
  OwnedDescriptorSetLayout layout_;  // set 2: atlas, low-resolution depth and light
  OwnedDescriptorPool pool_;
  OwnedPipelineLayout pipeline_layout_;  // frame, lighting (depth), particle sets; ParticleData
  OwnedSampler atlas_sampler_;
  Image atlas_;
  VkDescriptorSet full_set_ = VK_NULL_HANDLE;  // the atlas alone
  std::array<LowRes, 2> low_;                  // half, quarter
  OwnedPipeline full_pipeline_, low_pipeline_, depth_pipeline_, composite_pipeline_;
  struct PerFrameData {
    Buffer vertices;
    VkDeviceSize vertex_capacity = 0;  // bytes
    Buffer indices;
    uint32_t index_quads = 0;  // quads the index pattern covers
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

}  // namespace halogen::render
