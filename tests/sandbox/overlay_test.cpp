// The debug overlay's toggles change what the renderer's next frame records. The overlay's
// window (sandbox::build_overlay_window, what DebugOverlay draws in window mode) runs in a
// headless Dear ImGui context: the test moves the mouse onto a toggle and clicks it (hover,
// press, release: ImGui's buttons act on release), exactly the input the GLFW backend would
// hand over, and renders the helmet room (assets/scenes/helmet_room.json: two point lights, a
// shadowed spot, a sun) before and after with the settings the overlay wrote.
#include <map>
#include <string>

#include <imgui.h>
#include <gtest/gtest.h>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/debug_overlay.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::sandbox {
namespace {

using testing::VulkanTest;
constexpr uint32_t kW = 320, kH = 180;

// A Dear ImGui context with no window and no renderer backend: the font atlas is built so that
// frames can be laid out, and nothing is ever drawn.
class HeadlessImGui {
 public:
  HeadlessImGui() : context_(ImGui::CreateContext()) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(1280.0f, 2000.0f);  // tall: the whole auto-sized window is on screen, every toggle clickable
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~HeadlessImGui() { ImGui::DestroyContext(context_); }
  HeadlessImGui(const HeadlessImGui&) = delete;
  HeadlessImGui& operator=(const HeadlessImGui&) = delete;

  // One frame of the overlay with the mouse at (x, y) and its left button down or up.
  void frame(render::RendererSettings& settings, const OverlayModel& model, float x, float y, bool down) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(x, y);
    io.MouseDown[0] = down;
    ImGui::NewFrame();
    build_overlay_window(settings, model, &items);
    ImGui::Render();
  }

  // Clicks the toggle labelled `label` in the middle (a first frame lays the window out).
  void click(const std::string& label, render::RendererSettings& settings, const OverlayModel& model) {
    frame(settings, model, -1.0f, -1.0f, false);
    const auto it = items.find(label);
    ASSERT_NE(it, items.end()) << "the overlay has no toggle '" << label << "'";
    const float x = 0.5f * (it->second.min_x + it->second.max_x), y = 0.5f * (it->second.min_y + it->second.max_y);
    frame(settings, model, x, y, false);
    frame(settings, model, x, y, true);
    frame(settings, model, x, y, false);
  }

  std::map<std::string, OverlayItemRect> items;

 private:
  ImGuiContext* context_;
};

class OverlayToggles : public VulkanTest {
 protected:
  render::LoadedScene scene = render::load_scene_file(render::asset_path("scenes/helmet_room.json"));
  render::FrameDescription frame = render::frame_for_scene(scene, float(kW) / float(kH));
  render::PipelineCache cache{context(), ""};
  render::DeferredRenderer renderer{context(), cache, {kW, kH}};
  std::unique_ptr<render::GpuScene> gpu = renderer.upload(scene.asset);
  HeadlessImGui imgui;
  render::FrameStats stats;
  OverlayModel model() {
    OverlayModel m;
    m.stats = &stats;
    return m;
  }
  render::FrameStats render_next() { return stats = renderer.render(frame, *gpu); }
};

bool recorded(const render::FrameStats& s, const char* pass) { return s.pass(pass) && s.pass(pass)->recorded; }

TEST_F(OverlayToggles, ChoosingTiledInTheOverlayMakesTheNextFrameRecordTheTiledPassInsteadOfLightVolumes) {
  ASSERT_EQ(frame.lights.size(), 3u);
  const render::FrameStats volumes = render_next();
  EXPECT_TRUE(recorded(volumes, "light_query"));
  EXPECT_FALSE(recorded(volumes, "tiled_lights"));
  ASSERT_EQ(volumes.lights.size(), 3u);
  for (const render::LightStats& l : volumes.lights) EXPECT_TRUE(l.queried);
  EXPECT_GT(volumes.pixels_shaded, 0u);

  imgui.click("tiled", renderer.settings(), model());
  EXPECT_EQ(renderer.settings().lighting, render::LightingMethod::tiled);
  const render::FrameStats tiled = render_next();
  EXPECT_TRUE(recorded(tiled, "tiled_lights"));
  EXPECT_FALSE(recorded(tiled, "light_query"));
  EXPECT_EQ(tiled.tiles, ((kW + 15) / 16) * ((kH + 15) / 16));
  for (const render::LightStats& l : tiled.lights) EXPECT_FALSE(l.queried);
  // Tiled renders no local shadow maps: what had one is shaded unshadowed.
  EXPECT_EQ(tiled.lights_unshadowed, volumes.shadow_maps);
  EXPECT_EQ(tiled.shadow_maps, 0u);

  // And back: the next frame is the first one's again, light by light.
  imgui.click("stencil_volumes", renderer.settings(), model());
  const render::FrameStats again = render_next();
  EXPECT_TRUE(recorded(again, "light_query"));
  ASSERT_EQ(again.lights.size(), volumes.lights.size());
  for (std::size_t i = 0; i < again.lights.size(); ++i) EXPECT_EQ(again.lights[i].lit_pixels, volumes.lights[i].lit_pixels);
  EXPECT_EQ(again.shadow_maps, volumes.shadow_maps);
}

TEST_F(OverlayToggles, TheSunStencilCheckboxTurnsTheSunPrePassOffAndOnForTheNextFrame) {
  const render::FrameStats with = render_next();
  EXPECT_TRUE(with.sun_stencil);
  EXPECT_GT(with.sun_marked_pixels, 0u);
  imgui.click("sun stencil pre-pass", renderer.settings(), model());
  EXPECT_FALSE(renderer.settings().sun_stencil);
  const render::FrameStats without = render_next();
  EXPECT_FALSE(without.sun_stencil);
  EXPECT_EQ(without.sun_marked_pixels, 0u);
  imgui.click("sun stencil pre-pass", renderer.settings(), model());
  EXPECT_TRUE(render_next().sun_stencil);
}

TEST_F(OverlayToggles, AGBufferViewChosenInTheOverlayIsWhatTheNextFrameShows) {
  render_next();
  const render::HostImage final_image = renderer.read_output();
  imgui.click("albedo", renderer.settings(), model());
  EXPECT_EQ(renderer.settings().view, render::GBufferView::albedo);
  render_next();
  const render::HostImage albedo = renderer.read_output();
  ASSERT_EQ(albedo.pixels.size(), final_image.pixels.size());
  EXPECT_NE(albedo.pixels, final_image.pixels);
  // The floor box's albedo (0.55, 0.55, 0.5 linear) at the bottom centre, unlit: sRGB ~195.
  const std::size_t p = (std::size_t(kH - 4) * kW + kW / 2) * 4;
  EXPECT_NEAR(int(albedo.pixels[p + 0]), 194, 3);
  EXPECT_NEAR(int(albedo.pixels[p + 2]), 188, 3);
}

TEST_F(OverlayToggles, TheSunShadowAndCascadeCheckboxesWriteTheModelsSunSettings) {
  bool sun_shadows = true, stabilize = true;
  OverlayModel m = model();
  m.sun_shadows = &sun_shadows;
  m.stabilize_cascades = &stabilize;
  imgui.click("sun cascaded shadows", renderer.settings(), m);
  EXPECT_FALSE(sun_shadows);
  EXPECT_TRUE(stabilize);
  imgui.click("stabilised cascades", renderer.settings(), m);
  EXPECT_FALSE(stabilize);
  // Without the sun in the model the checkboxes are not there to click.
  imgui.frame(renderer.settings(), model(), -1.0f, -1.0f, false);
  imgui.items.clear();
  imgui.frame(renderer.settings(), model(), -1.0f, -1.0f, false);
  EXPECT_EQ(imgui.items.count("sun cascaded shadows"), 0u);
  EXPECT_EQ(imgui.items.count("tiled"), 1u);
}

TEST_F(OverlayToggles, ThePostToggleAndToneCurveWriteTheModelsPostSettingsAndTheNextFrameRecordsThePost) {
  render::PostProcess post;
  bool changed = false;
  OverlayModel m = model();
  m.post = &post;
  m.post_changed = &changed;
  imgui.click("bloom", renderer.settings(), m);
  EXPECT_TRUE(post.bloom.enabled);
  EXPECT_TRUE(changed);
  imgui.click("aces", renderer.settings(), m);
  EXPECT_EQ(post.tone, render::ToneCurve::aces);
  changed = false;
  imgui.click("bloom", renderer.settings(), m);
  EXPECT_FALSE(post.bloom.enabled);
  EXPECT_TRUE(changed);
  imgui.click("bloom", renderer.settings(), m);
  frame.post = post;
  const render::FrameStats s = render_next();
  EXPECT_TRUE(recorded(s, "post"));
  EXPECT_TRUE(recorded(s, "bloom_down_1"));
  EXPECT_FALSE(recorded(s, "output"));
  // Without post settings in the model the toggles are not there.
  imgui.items.clear();
  imgui.frame(renderer.settings(), model(), -1.0f, -1.0f, false);
  EXPECT_EQ(imgui.items.count("film grain"), 0u);
}

TEST_F(OverlayToggles, TheNearFieldToggleTurnsTheDepthOfFieldsNearFieldPassesOff) {
  render::PostProcess post;
  post.dof.enabled = true;
  post.dof.focus_distance = 4.0f;  // a 1 m band: most of the view is out of focus
  post.dof.focus_range = 1.0f;
  bool changed = false;
  OverlayModel m = model();
  m.post = &post;
  m.post_changed = &changed;
  frame.post = post;
  EXPECT_TRUE(recorded(render_next(), "dof_near_tiles"));
  EXPECT_TRUE(renderer.settings().dof_near_field);
  imgui.click("DoF near field", renderer.settings(), m);
  EXPECT_FALSE(renderer.settings().dof_near_field);
  const render::FrameStats s = render_next();
  EXPECT_FALSE(recorded(s, "dof_near_tiles"));
  EXPECT_TRUE(recorded(s, "dof_gather"));
}

}  // namespace
}  // namespace halogen::sandbox
