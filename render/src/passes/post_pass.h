// Post-processing (issue 23; docs/RENDERING.md "Post-processing"): the passes between the
// lighting and the display, from FrameDescription::post. In graph order:
//   motion_tiles      motion blur: per 16x16 tile the longest motion in RT2 (McGuire's TileMax)
//   motion_neighbors  per tile the longest of its 3x3 tiles' (NeighborMax)
//   motion_blur       RT0 blurred along those (the reconstruction) into an RGBA16F image that
//                     every pass below reads instead of RT0 (the bloom of a moving light streaks)
//   dof_prepare       depth of field: the frame at half size with each pixel's circle of confusion
//   dof_near_tiles    per 16x16 tile the largest near CoC (RendererSettings::dof_near_field)
//   dof_near_dilate   per tile the largest of those that reach it
//   dof_gather        the half-size image blurred by those circles, and its near field spread
//                     over what is behind it (RendererSettings::dof_taps taps each)
//   post_lut          the frame's colour-correction LUTs (baked on the CPU by a job) copied
//                     from the slot's staging buffer into the slot's two 3D images
//   bloom_down_1..N   the frame above the threshold into half size, then each level into half of it
//   bloom_up_N-1..1   each level's tent-filtered up-sample added onto the level above
//   post              the depth of field's blend, exposure, bloom, tone curve, the LUTs blended
//                     by depth, grain: the frame to the display image (the output pass then has
//                     no work)
// Depth of field's are recorded only when its in-focus band leaves part of the visible depth out.
// Motion blur's passes are recorded only when something in the frame moves (a camera, a draw's
// matrix, a skinned vertex differs from last frame's): a still frame is the frame without it.
// Each is a graph pass with its own timestamps (FrameStats::passes); an effect that is off adds
// no pass, and with nothing on "post" is culled and the output pass draws as before.
// DeferredRenderer owns one (deferred_renderer.cpp: prepare, build_graph, create_targets).
#pragma once

#include <array>
#include <map>
#include <utility>

#include "passes/core.h"

namespace halogen::render {

class PostPass : public PassModule {
 public:
  explicit PostPass(Core& core);
  const char* name() const override { return "post"; }
  // The bloom levels at the frame's size, and the sets naming RT0 (after Core::create_targets;
  // the caller waited for the device).
  void create_targets(uint32_t w, uint32_t h);
  // The CPU side of the frame (its slot is free): validates the settings, writes the slot's
  // LUTs into its staging buffer (re-making its images when the size changed), and tells the
  // output pass whether the post pass writes the display instead.
  void prepare(const FrameDescription& frame, const RendererSettings& settings);
  void add(PassContext& pc) override;

 private:
  struct Slot {
    uint32_t lut_size = 0;
    Image near_lut, far_lut;
    Buffer staging;  // near then far, lut_size^3 RGBA8 each
    VkDescriptorSet set = VK_NULL_HANDLE;
  };
  void make_luts(Slot& slot, uint32_t size);
  void write_slot_set(Slot& slot);
  VkPipeline post_pipeline(bool external);
  VkPipeline bloom_pipeline(int kind);  // 0 first down-sample, 1 down-sample, 2 up-sample
  // A full-screen triangle's pipeline drawing `fragment` into one `format` target, made the first
  // time it is asked for.
  VkPipeline fullscreen_pipeline(OwnedPipeline& pso, VkPipelineLayout layout, const char* fragment, VkFormat format);
  void record_bloom(VkCommandBuffer cmd, uint32_t target, VkDescriptorSet source, glm::vec2 source_size, int kind);
  void record_post(VkCommandBuffer cmd);
  // An image of this module's in the graph, kept sampled between frames.
  static ResourceId keep_image(PassContext& pc, const char* label, const Image& image);
  // The motion blur's three passes; returns its image (what the passes after it read).
  ResourceId add_motion_blur(PassContext& pc);
  // The depth of field's passes over `source`; returns its blur and its near field.
  std::pair<ResourceId, ResourceId> add_dof(PassContext& pc, ResourceId source);
  void record_motion(VkCommandBuffer cmd, bool neighbors);
  void record_motion_blur(VkCommandBuffer cmd);
  VkPipeline dof_gather_pipeline();  // with or without the near field, as this frame asks
  void record_dof(VkCommandBuffer cmd, bool gather);
  void record_dof_tiles(VkCommandBuffer cmd, bool dilate);
  // The sets that read the frame's HDR light bilinearly: RT0, or the motion blur's image.
  VkDescriptorSet frame_source_set() const { return blur_ ? blurred_set_ : down_sets_[0]; }

  Core& core_;
  OwnedDescriptorPool pool_;
  OwnedSampler linear_sampler_;  // bilinear, clamped: bloom taps and the LUTs
  OwnedDescriptorSetLayout post_layout_;   // set 2 of post.frag
  OwnedDescriptorSetLayout bloom_layout_;  // set 1 of the bloom shaders
  OwnedPipelineLayout post_pipeline_layout_;
  OwnedPipelineLayout bloom_pipeline_layout_;
  std::map<uint32_t, OwnedPipeline> post_pipelines_;  // by the specialization key
  std::array<OwnedPipeline, 3> bloom_pipelines_;
  OwnedPipelineLayout motion_tiles_layout_;  // the frame and lighting sets (RT2), BloomData
  OwnedPipeline motion_tiles_pipeline_, motion_neighbors_pipeline_;
  Image motion_tiles_, motion_neighbors_;  // one texel per kMotionTile^2 pixels, RG16F half-velocities
  VkDescriptorSet neighbors_set_ = VK_NULL_HANDLE;  // the neighbour pass's source: motion_tiles_
  OwnedDescriptorSetLayout motion_blur_set_layout_;  // set 2 of post_motion_blur.frag: RT0, the neighbour tiles
  OwnedPipelineLayout motion_blur_layout_;
  OwnedPipeline motion_blur_pipeline_;
  Image blurred_;  // full size, RGBA16F: RT0 motion-blurred, stored as RT0 stores it
  VkDescriptorSet motion_blur_set_ = VK_NULL_HANDLE;  // its sources
  VkDescriptorSet blurred_set_ = VK_NULL_HANDLE;      // blurred_, bilinear: the passes after it
  OwnedPipelineLayout dof_prepare_layout_;  // the frame and lighting sets (depth), RT0 bilinear, DofData
  OwnedPipeline dof_prepare_pipeline_;
  std::array<OwnedPipeline, 2> dof_gather_pipelines_;  // without, with the near field
  OwnedPipeline dof_tiles_pipeline_, dof_dilate_pipeline_;
  OwnedPipelineLayout dof_gather_layout_;  // the frame set, the half-size image, the dilated tiles
  Image dof_half_, dof_blur_, dof_near_;  // half size, RGBA16F: colour and signed CoC; blurred; near field
  Image dof_tiles_, dof_dilated_;          // one texel per kDofTile^2 half-size pixels, R16G16F
  VkDescriptorSet dof_gather_set_ = VK_NULL_HANDLE;  // the gather's source: dof_half_
  VkDescriptorSet dof_tiles_set_ = VK_NULL_HANDLE;   // the dilation's source: dof_tiles_
  VkDescriptorSet dof_dilated_set_ = VK_NULL_HANDLE; // the gather's search radii: dof_dilated_
  std::array<Image, kMaxBloomLevels> bloom_;  // level i: (w, h) >> (i + 1), RGBA16F
  std::array<VkDescriptorSet, kMaxBloomLevels> down_sets_{};  // level i's source: RT0, or level i - 1
  std::array<VkDescriptorSet, kMaxBloomLevels> up_sets_{};    // level i's source: level i + 1
  PerFrame<Slot> slots_;
  uint32_t key_ = 0;  // this frame's post pipeline
  bool active_ = false;
  bool blur_ = false;  // motion blur on and something moves
  bool dof_ = false;   // depth of field on and its band leaves some visible depth out
  bool near_field_ = false;  // and its near field spreads (RendererSettings::dof_near_field)
  uint32_t motion_samples_ = 12, dof_taps_ = 24;  // RendererSettings'
};

}  // namespace halogen::render
