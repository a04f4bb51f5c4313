// The decal pass: box volumes that blend a subset of the G-buffer (albedo, and normal and
// specular where the kind has them) and fix RT0's pre-baked light through the intensity channel
// (decal.frag); depth is never written. Owns the decal kinds' array textures (set_decals), the
// per-decal buffer and the unit cube it draws.
#pragma once

#include "halogen/render/decal_set.h"
#include "passes/core.h"

namespace halogen::render {

class DecalPass : public PassModule {
 public:
  explicit DecalPass(Core& core);
  const char* name() const override { return "decals"; }
  void add(PassContext& pc) override;

  // The kinds of `set` as layers of the two array textures (mip-mapped), and their parameters.
  void upload(const DecalSet& set);
  std::size_t kind_count() const { return kinds_.size(); }
  // Per frame, before recording: DecalData for each of the frame's decals.
  void write_decals(const FrameDescription& frame);
  // The depth binding of the slot's set, after the targets are made again.
  void write_target_descriptors();

 private:
  void record(VkCommandBuffer cmd);
  struct KindParams {
    glm::vec4 fade;      // DecalData::fade
    glm::vec4 specular;  // DecalData::specular
  };
  Core& core_;
  OwnedDescriptorSetLayout layout_;  // depth, the kinds' albedo and normal arrays, DecalData per decal
  OwnedPipelineLayout pipeline_layout_;
  OwnedPipeline pipeline_;
  Buffer cube_vertices_;
  Buffer cube_indices_;
  Image albedo_;  // one layer per kind (a 1x1 placeholder until set_decals)
  Image normal_;
  std::vector<KindParams> kinds_;
  struct PerFrameData {
    VkDescriptorSet set = VK_NULL_HANDLE;  // set 1: depth, the kinds' textures, the frame's decals
    Buffer buffer;  // DecalData per decal of the frame
    std::size_t capacity = 0;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

}  // namespace halogen::render
