// LocalLighting: how a frame's local lights are shaded (RendererSettings::lighting,
// docs/RENDERING.md "Lighting methods"). One implementation per method:
//   StencilVolumes  the talk's: light_query marks and counts lit pixels, the lighting pass shades
//                   them under conditional rendering (stencil_volumes.cpp)
//   FullScreen      a full-screen pass per light inside the lighting pass (full_screen_lights.cpp)
//   Tiled           two compute dispatches after the lighting pass (tiled_lights.cpp)
//   ForwardSingle   the geometry pass shades every light reaching an object (forward_lights.cpp)
//   ForwardMulti    each object again per light after the weapon pass (forward_lights.cpp)
// The renderer calls the active method at the points of the frame where methods differ; a
// method's own passes are pass modules in the frame order that have work only when it is active.
#pragma once

#include "passes/core.h"

namespace halogen::render {

class LocalLighting {
 public:
  virtual ~LocalLighting() = default;
  virtual LightingMethod kind() const = 0;
  // Makes the method's pipelines the first time a frame uses it.
  virtual void ensure_pipelines() {}
  // Whether the method renders local lights' shadow maps (LightList marks the lights it shadows;
  // the others count as unshadowed).
  virtual bool shadow_maps() const { return false; }
  // Whether its volumes are drawn over the weapon again (LightList prepares those draws).
  virtual bool weapon_lights() const { return false; }
  // This frame's CPU work, after Core::frame.lights is built.
  virtual void prepare() {}
  // The geometry pass's pipeline for a kind of part; null: the G-buffer's own.
  virtual VkPipeline geometry_pipeline(bool /*skinned*/, bool /*double_sided*/) const { return VK_NULL_HANDLE; }
  // Lights shaded inside the lighting pass (the talk's volumes, full-screen passes): whether there
  // are any this frame, what they read beyond the lighting pass's own inputs, and their commands,
  // recorded inside the lighting pass's render pass instance after the sun.
  virtual bool shades_in_lighting_pass() const { return false; }
  virtual void declare_lighting(PassBuilder& /*b*/) {}
  virtual void record_lighting(VkCommandBuffer /*cmd*/) {}
  // After the frame's fence: the method's per-light statistics.
  virtual void read_results(FrameStats& /*stats*/) {}
};

}  // namespace halogen::render
