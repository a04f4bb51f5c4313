// DebugOverlay: the sandbox's Dear ImGui window in window mode (libimgui-dev 1.86 and its
// GLFW + Vulkan backends): frame time per pass (timestamp queries), light, draw and culling
// statistics, the G-buffer channel views and a toggle for each optimisation. Drawn into the
// swapchain image after the output pass (ExternalTarget::overlay). F1 shows and hides it.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/frame.h"

struct GLFWwindow;

namespace halogen::render {
class Context;
}

namespace halogen::sandbox {

// What the overlay shows and lets the user change, besides the renderer's settings.
struct OverlayModel {
  const render::FrameStats* stats = nullptr;
  const gameplay::ExtractionStats* extraction = nullptr;
  double frame_ms = 0.0;
  uint64_t ticks = 0;
  // Dynamic resolution: the render's size and its scale of the window's; the frame time it
  // holds (0: off). A render_width of 0 shows neither.
  uint32_t render_width = 0, render_height = 0;
  float render_scale = 1.0f;
  double target_frame_ms = 0.0;
  bool* stabilize_cascades = nullptr;  // the sun's CascadeSettings::stabilize
  bool* sun_shadows = nullptr;         // the sun's cast_shadows
  // Post-processing the toggles and sliders edit (the frame's, copied by the caller), and set
  // to true when one of them changed it (the caller then makes it the extractor's override).
  render::PostProcess* post = nullptr;
  bool* post_changed = nullptr;
  // The level's pre-baked light: its probes (ProbeComponents, how many baked) and the state of
  // its probe and lightmap files ("baked", "missing", "stale", "corrupt"); null: not shown.
  uint32_t probes = 0, probes_baked = 0;
  const char* probe_state = nullptr;
  const char* lightmap_state = nullptr;
  uint32_t lightmap_pages = 0;
  // The last level hot reload's line (level_reload.h), and whether it failed; null: none yet.
  const char* reload_notice = nullptr;
  bool reload_failed = false;
};

// Where a toggle of the overlay's window was drawn, in ImGui's screen coordinates.
struct OverlayItemRect {
  float min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

// The overlay's window (statistics and every toggle), built with Dear ImGui into the current
// ImGui context, between the caller's ImGui::NewFrame() and ImGui::Render(); the toggles write
// `settings` and the model's pointers. DebugOverlay::build calls it with the GLFW window's
// input; it needs no window or device, so tests drive it in a headless ImGui context with
// input they make (tests/sandbox/overlay_test.cpp). `where`, when given, receives the rectangle
// of each radio button and checkbox by its label.
void build_overlay_window(render::RendererSettings& settings, const OverlayModel& model,
                          std::map<std::string, OverlayItemRect>* where = nullptr);

class DebugOverlay {
 public:
  DebugOverlay(const render::Context& ctx, GLFWwindow* window, VkFormat format, uint32_t image_count);
  ~DebugOverlay();
  DebugOverlay(const DebugOverlay&) = delete;
  DebugOverlay& operator=(const DebugOverlay&) = delete;

  // Builds this frame's UI (call once per frame, before drawing).
  void build(render::RendererSettings& settings, const OverlayModel& model);
  // The ExternalTarget::overlay for the image `view` of size w x h.
  std::function<void(VkCommandBuffer)> recorder(VkImageView view, uint32_t w, uint32_t h);
  bool visible() const { return visible_; }
  void set_visible(bool v) { visible_ = v; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool visible_ = true;
};

}  // namespace halogen::sandbox
