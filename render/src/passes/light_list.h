// LightList: the frame's local lights prepared on the CPU for every lighting method: per light
// its volume (how it is drawn: marked, unmarked, camera inside), its shader constants, whether it
// renders a shadow map this frame and at what strength; and for the talk's method the lights that
// reach the weapon view-model, drawn again with the weapon's projection over its pixels.
#pragma once

#include "passes/core.h"

namespace halogen::render {

class LightList {
 public:
  // Prepares core.frame.lights for the frame (core.frame.desc). `shadow_maps`: the method renders
  // local shadow maps (otherwise shadowed lights are counted as unshadowed); `volumes`: lights
  // are drawn as volumes in the world's depth range (the talk's method; otherwise every pixel is
  // in range), and those reaching the weapon get a second draw in its range.
  void prepare(Core& core, bool shadow_maps, bool volumes);

  uint32_t unshadowed = 0;   // this frame's lights with a shadow the method does not render
  uint32_t non_finite = 0;   // this frame's lights with a non-finite field, not drawn
  std::vector<int32_t> weapon_index;  // per light: index into weapon_draws, or -1
  std::vector<LightDraw> weapon_draws;
  VkRect2D weapon_scissor{};  // the weapon's pixels lie inside: its lights rasterize nothing else

 private:
  // The weapon's bounding sphere in world space (radius < 0: no weapon this frame), and the
  // screen rectangle its pixels lie in (weapon_scissor; the whole target if it reaches behind
  // the eye).
  glm::vec4 weapon_sphere(const FrameDescription& frame, const GpuScene& scene, uint32_t w, uint32_t h);
  bool warned_non_finite_ = false;
};

}  // namespace halogen::render
