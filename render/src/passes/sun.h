// The sun and the sky. Two graph passes and the lighting pass's first draws:
//   sun_reach   the sun pre-pass's test over the whole screen (G-buffer sun occlusion > 0),
//               nothing written, counted by an occlusion query whose result predicates the
//               cascades' draws: an interior view renders none (the talk's "conditional
//               rendering skips shadow maps", for the sun)
//   sun_shadow  the cascaded shadow maps, 2x2 tiles of kCascadeSize in one 1024x1024 D16 map
//   (lighting)  the sky on pixels without geometry ("the skybox is drawn here"), then the sun: a
//               stencil pre-pass marks pixels with sun occlusion > 0, a full-screen triangle at
//               the far plane (depth GREATER: geometry only) shades the marked ones
#pragma once

#include "passes/core.h"
#include "passes/shadow_maps.h"

namespace halogen::render {

class Sun {
 public:
  Sun(Core& core, ShadowMaps& shadows);

  // Per frame, before recording: the cascades' block of the lighting set.
  void write(const FrameDescription& frame, const RendererSettings& settings);
  // The two graph passes (sun_reach, sun_shadow).
  void add_passes(PassContext& pc);
  // Whether the lighting pass has sun or sky work, and its resources.
  bool lights_frame() const;
  void declare_lighting(PassBuilder& b) const;
  // Inside the lighting pass (its sets bound, stencil cleared): the sky, then every sun.
  void record_lighting(VkCommandBuffer cmd);
  // Before the frame's passes (outside any render pass): resets the sun's queries.
  void reset_queries(VkCommandBuffer cmd) const;
  // After the frame's fence: whether the cascades were skipped, the sun's marked pixels.
  void read_results(FrameStats& stats) const;

  const Image& cascade_map() const { return cascade_map_; }
  VkBuffer predicate() const { return per_frame_->predicate.handle(); }
  // Cascades with nothing to draw would shadow nothing: without a caster in any of them the sun
  // is shaded by its G-buffer occlusion alone and no cascade pass is recorded.
  static bool has_casters(const SunShadow& sun);

 private:
  bool shadowed() const;     // the frame's cascades have casters (and geometry to receive them)
  bool conditional() const;  // the cascades' draws are predicated on the sun's reach
  void record_reach(VkCommandBuffer cmd);
  void record_cascades(VkCommandBuffer cmd);

  Core& core_;
  ShadowMaps& shadows_;
  RatePipelines sun_[2];         // [cascades]: every pixel with geometry
  RatePipelines sun_marked_[2];  // [cascades]: the marked pixels only
  OwnedPipeline mark_;           // pre-pass: stencil-mark pixels with sun occlusion > 0
  OwnedPipeline reach_;          // the same test before the cascades, only counted
  OwnedPipeline sky_;            // the background, on pixels at the far plane
  Image cascade_map_;            // the cascades, 2x2 tiles of kCascadeSize
  struct PerFrameData {
    OwnedQueryPool mark_query;   // pixels the pre-pass marked
    OwnedQueryPool reach_query;  // pixels the sun can reach, before the cascades
    Buffer predicate;            // reach_query's result, for conditional rendering (FrameState::sun_predicate)
    Buffer shadow_buffer;        // SunShadowData (uniform, lighting set binding 7)
    OwnedQueryPool cascade_statistics;  // pipeline statistics around the cascades' draws
    bool ran_reach = false, ran_mark = false, ran_cascades = false;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

}  // namespace halogen::render
