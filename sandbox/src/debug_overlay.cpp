// See debug_overlay.h.
#include "halogen/sandbox/debug_overlay.h"

#include <map>
#include <string>
#include <utility>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "halogen/render/context.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/vk_owned.h"

namespace halogen::sandbox {
namespace {

void check_imgui_vk(VkResult r) {
  if (r != VK_SUCCESS) throw render::Error("Dear ImGui's Vulkan backend failed: VkResult " + std::to_string(int(r)));
}

}  // namespace

struct DebugOverlay::Impl {
  const render::Context& ctx;
  VkFormat format;
  render::OwnedRenderPass render_pass;
  render::OwnedDescriptorPool pool;
  // One framebuffer per swapchain image view and size; dropped when the size changes.
  std::map<VkImageView, render::OwnedFramebuffer> framebuffers;
  uint32_t fb_width = 0, fb_height = 0;
  bool built = false;

  Impl(const render::Context& c, VkFormat f) : ctx(c), format(f) {}
};

DebugOverlay::DebugOverlay(const render::Context& ctx, GLFWwindow* window, VkFormat format, uint32_t image_count)
    : impl_(std::make_unique<Impl>(ctx, format)) {
  // ImGui 1.86's Vulkan backend needs a render pass: one colour attachment, loaded and kept in
  // COLOR_ATTACHMENT_OPTIMAL (the renderer transitions to present afterwards).
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  dep.dstSubpass = 0;
  dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rp.attachmentCount = 1;
  rp.pAttachments = &color;
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 1;
  rp.pDependencies = &dep;
  VkRenderPass pass;
  HALOGEN_VK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &pass));
  impl_->render_pass = render::OwnedRenderPass(ctx.device(), pass);

  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pi.maxSets = 4;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  VkDescriptorPool pool;
  HALOGEN_VK(vkCreateDescriptorPool(ctx.device(), &pi, nullptr, &pool));
  impl_->pool = render::OwnedDescriptorPool(ctx.device(), pool);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the binary
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForVulkan(window, true);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = ctx.instance();
  info.PhysicalDevice = ctx.physical_device();
  info.Device = ctx.device();
  info.QueueFamily = ctx.queue_family();
  info.Queue = ctx.queue();
  info.DescriptorPool = pool;
  info.MinImageCount = std::max(image_count, 2u);
  info.ImageCount = std::max(image_count, 2u);
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = check_imgui_vk;
  ImGui_ImplVulkan_Init(&info, pass);
  ctx.submit_and_wait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

DebugOverlay::~DebugOverlay() {
  vkDeviceWaitIdle(impl_->ctx.device());
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void DebugOverlay::build(render::RendererSettings& settings, const OverlayModel& model) {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  impl_->built = true;
  if (visible_) build_overlay_window(settings, model);
  ImGui::Render();
}

void build_overlay_window(render::RendererSettings& settings, const OverlayModel& model,
                          std::map<std::string, OverlayItemRect>* where) {
  auto note = [where](const char* label) {
    if (!where) return;
    const ImVec2 min = ImGui::GetItemRectMin(), max = ImGui::GetItemRectMax();
    (*where)[label] = OverlayItemRect{min.x, min.y, max.x, max.y};
  };
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("Halogen (F1 hides)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("frame %.2f ms   tick %llu", model.frame_ms, static_cast<unsigned long long>(model.ticks));
  if (model.render_width > 0)
    ImGui::Text("render %ux%u (%.0f %% of the window)%s", model.render_width, model.render_height,
                100.0 * model.render_scale, model.target_frame_ms > 0.0 ? "" : ", dynamic resolution off");
  if (model.target_frame_ms > 0.0) ImGui::Text("dynamic resolution: holding %.0f ms", model.target_frame_ms);
  if (model.reload_notice) {  // a level hot reload's outcome: a broken edit in red, until the next
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
    ImGui::TextColored(model.reload_failed ? ImVec4(1.0f, 0.35f, 0.3f, 1.0f) : ImVec4(0.5f, 1.0f, 0.5f, 1.0f), "%s",
                       model.reload_notice);
    ImGui::PopTextWrapPos();
  }
  if (model.stats && ImGui::CollapsingHeader("GPU time per pass", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const render::PassStats& p : model.stats->passes)
      ImGui::Text("%-12s %s %7.2f ms", p.name.c_str(), p.recorded ? "ran    " : "culled ", p.gpu_ms);
    ImGui::Text("draws %u, triangles %llu", model.stats->draws, static_cast<unsigned long long>(model.stats->triangles));
  }
  if (model.stats && ImGui::CollapsingHeader("Lights", ImGuiTreeNodeFlags_DefaultOpen)) {
    const render::FrameStats& s = *model.stats;
    ImGui::Text("local lights %u, lit nothing %u, pixels shaded %llu", s.lights_submitted, s.lights_lit_nothing,
                static_cast<unsigned long long>(s.pixels_shaded));
    ImGui::Text("shadow maps %u (light lit nothing %u), shadow draws %u", s.shadow_maps, s.shadow_maps_lit_nothing,
                s.shadow_draws);
    ImGui::Text("sun cascades %u, cascade draws %u, sun-marked pixels %llu", s.cascades, s.cascade_draws,
                static_cast<unsigned long long>(s.sun_marked_pixels));
    if (s.observed) {  // what the device ran (pipeline statistics), beside what was recorded
      uint64_t vertices = 0, fragments = 0, shadow_vertices = 0;
      uint32_t ran_nothing = 0;
      for (const render::LightStats& l : s.lights) {
        vertices += l.shading_vertices;
        fragments += l.shading_fragments;
        shadow_vertices += l.shadow_vertices;
        ran_nothing += l.queried && l.shading_vertices == 0 ? 1 : 0;
      }
      ImGui::Text("device ran: light shading %llu vertices, %llu fragments; %u lights none", (unsigned long long)vertices,
                  (unsigned long long)fragments, ran_nothing);
      ImGui::Text("device ran: shadow maps %llu vertices, cascades %llu vertices", (unsigned long long)shadow_vertices,
                  (unsigned long long)s.cascade_vertices);
    }
  }
  if (model.extraction && ImGui::CollapsingHeader("Culling", ImGuiTreeNodeFlags_DefaultOpen)) {
    const gameplay::ExtractionStats& e = *model.extraction;
    ImGui::Text("objects %u, culled %u, draw parts %u", e.objects, e.objects_culled, e.draw_parts);
    ImGui::Text("lights %u, culled %u; shadow lists %u", e.lights, e.lights_culled, e.shadow_lists);
    ImGui::Text("shadow objects culled %u, small skipped %u", e.shadow_objects_culled, e.shadow_objects_small);
    ImGui::Text("cascade parts %u, small skipped %u", e.cascade_parts, e.cascade_objects_small);
    ImGui::Text("coarser LODs: %u on screen, %u in cascades", e.lod_coarser_objects, e.cascade_lod_coarser_objects);
    ImGui::Text("transparent parts %u (forward pass, back to front)", e.transparent_parts);
    ImGui::Text("particles %u in %u emitters (%u emitters culled)", e.particles, e.particle_emitters,
                e.particle_emitters_culled);
  }
  if (model.probe_state && ImGui::CollapsingHeader("Pre-baked light", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Text("probes %u, baked %u (%s)", model.probes, model.probes_baked, model.probe_state);
    ImGui::Text("lightmaps: %s, %u pages", model.lightmap_state ? model.lightmap_state : "?", model.lightmap_pages);
    if (model.extraction)
      ImGui::Text("IBL: %u objects from the probes, %u maps kept from last frame", model.extraction->ibl_objects,
                  model.extraction->ibl_maps_reused);
  }
  if (ImGui::CollapsingHeader("View and optimisations", ImGuiTreeNodeFlags_DefaultOpen)) {
    int view = static_cast<int>(settings.view);
    for (int v = 0; v < static_cast<int>(render::GBufferView::count); ++v) {
      if (v % 4) ImGui::SameLine();
      const char* label = render::gbuffer_view_name(static_cast<render::GBufferView>(v));
      ImGui::RadioButton(label, &view, v);
      note(label);
    }
    settings.view = static_cast<render::GBufferView>(view);
    int method = static_cast<int>(settings.lighting);
    for (int m = 0; m < static_cast<int>(render::LightingMethod::count); ++m) {
      if (m % 3) ImGui::SameLine();
      const char* label = render::lighting_method_name(static_cast<render::LightingMethod>(m));
      ImGui::RadioButton(label, &method, m);
      note(label);
    }
    settings.lighting = static_cast<render::LightingMethod>(method);
    auto checkbox = [&](const char* label, bool* value) {
      ImGui::Checkbox(label, value);
      note(label);
    };
    checkbox("conditional rendering (occlusion-query predicates)", &settings.conditional_rendering);
    checkbox("sun stencil pre-pass", &settings.sun_stencil);
    if (model.sun_shadows) checkbox("sun cascaded shadows", model.sun_shadows);
    if (model.stabilize_cascades) checkbox("stabilised cascades", model.stabilize_cascades);
  }
  if (model.post && ImGui::CollapsingHeader("Post-processing", ImGuiTreeNodeFlags_DefaultOpen)) {
    render::PostProcess& p = *model.post;
    bool changed = false;
    auto toggle = [&](const char* label, bool* value, bool same_line) {
      if (same_line) ImGui::SameLine();
      changed |= ImGui::Checkbox(label, value);
      note(label);
    };
    toggle("bloom", &p.bloom.enabled, false);
    toggle("colour correction", &p.color.enabled, true);
    toggle("film grain", &p.grain.enabled, true);
    toggle("motion blur", &p.motion_blur.enabled, true);
    toggle("depth of field", &p.dof.enabled, true);
    toggle("lens reflections", &p.lens.enabled, false);
    int tone = static_cast<int>(p.tone);
    for (int c = 0; c < 3; ++c) {
      if (c) ImGui::SameLine();
      const char* label = render::tone_curve_name(static_cast<render::ToneCurve>(c));
      changed |= ImGui::RadioButton(label, &tone, c);
      note(label);
    }
    p.tone = static_cast<render::ToneCurve>(tone);
    changed |= ImGui::SliderFloat("exposure", &p.exposure, 0.1f, 4.0f, "%.2f");
    changed |= ImGui::SliderFloat("bloom intensity", &p.bloom.intensity, 0.0f, 2.0f, "%.2f");
    changed |= ImGui::SliderFloat("grain intensity", &p.grain.intensity, 0.0f, 0.2f, "%.3f");
    changed |= ImGui::SliderFloat("motion blur shutter", &p.motion_blur.shutter, 0.0f, 2.0f, "%.2f");
    changed |= ImGui::SliderFloat("focus distance", &p.dof.focus_distance, 0.1f, 100.0f, "%.1f m");
    // The renderer's quality knobs for them (not the look: docs/BENCHMARKS.md "Post-processing
    // against references" has their time against error).
    ImGui::Checkbox("DoF near field", &settings.dof_near_field);
    note("DoF near field");
    int taps = static_cast<int>(settings.motion_blur_samples);
    if (ImGui::SliderInt("motion blur taps", &taps, 1, 64)) settings.motion_blur_samples = static_cast<uint32_t>(taps);
    taps = static_cast<int>(settings.dof_taps);
    if (ImGui::SliderInt("DoF taps", &taps, 1, 128)) settings.dof_taps = static_cast<uint32_t>(taps);
    // The colour correction's curves drawn: the grey ramp in, the graded luminance out.
    float near_curve[32], far_curve[32];
    for (int i = 0; i < 32; ++i) {
      const glm::vec3 v(float(i) / 31.0f);
      const glm::vec3 weights(0.2126f, 0.7152f, 0.0722f);
      near_curve[i] = glm::dot(render::apply_color_grade(p.color.near_grade, v), weights);
      far_curve[i] = glm::dot(render::apply_color_grade(p.color.far_grade, v), weights);
    }
    ImGui::PlotLines("near curve", near_curve, 32, 0, nullptr, 0.0f, 1.0f, ImVec2(120, 48));
    ImGui::SameLine();
    ImGui::PlotLines("far curve", far_curve, 32, 0, nullptr, 0.0f, 1.0f, ImVec2(120, 48));
    if (changed && model.post_changed) *model.post_changed = true;
  }
  ImGui::End();
}

std::function<void(VkCommandBuffer)> DebugOverlay::recorder(VkImageView view, uint32_t w, uint32_t h) {
  if (!impl_->built) return {};
  impl_->built = false;
  if (w != impl_->fb_width || h != impl_->fb_height) {
    vkDeviceWaitIdle(impl_->ctx.device());
    impl_->framebuffers.clear();
    impl_->fb_width = w;
    impl_->fb_height = h;
  }
  auto it = impl_->framebuffers.find(view);
  if (it == impl_->framebuffers.end()) {
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = impl_->render_pass;
    fi.attachmentCount = 1;
    fi.pAttachments = &view;
    fi.width = w;
    fi.height = h;
    fi.layers = 1;
    VkFramebuffer fb;
    HALOGEN_VK(vkCreateFramebuffer(impl_->ctx.device(), &fi, nullptr, &fb));
    it = impl_->framebuffers.emplace(view, render::OwnedFramebuffer(impl_->ctx.device(), fb)).first;
  }
  const VkFramebuffer fb = it->second;
  const VkRenderPass pass = impl_->render_pass;
  return [fb, pass, w, h](VkCommandBuffer cmd) {
    ImDrawData* data = ImGui::GetDrawData();
    if (!data || data->CmdListsCount == 0) return;
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = pass;
    begin.framebuffer = fb;
    begin.renderArea = {{0, 0}, {w, h}};
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(data, cmd);
    vkCmdEndRenderPass(cmd);
  };
}

}  // namespace halogen::sandbox
