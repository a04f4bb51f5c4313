// See lighting_pass.h.
#include "passes/lighting_pass.h"

#include <algorithm>

namespace halogen::render {

void LightingPass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  const bool local = f.method->shades_in_lighting_pass();
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(f.gbuffer[0], use::color_blend);
        for (uint32_t i = 1; i < kGBufferTargets; ++i) b.use(f.gbuffer[i], use::sampled);
        b.use(f.depth, use::depth_read_stencil_write);
        sun_.declare_lighting(b);
        if (local) f.method->declare_lighting(b);
        b.has_work(sun_.lights_frame() || local, "no sun, sky or local light to shade here");
      },
      [this, local](VkCommandBuffer cmd) {
        core_.begin_lighting(cmd, true);
        set_viewport(cmd, core_.frame.w, core_.frame.h);
        core_.bind_lighting_sets(cmd);
        sun_.record_lighting(cmd);
        if (local) core_.frame.method->record_lighting(cmd);
        vkCmdEndRendering(cmd);
      });
}

OutputPass::OutputPass(Core& core) : core_(core) {
  const VkDescriptorSetLayoutBinding bindings[] = {  // RT0's samples multisampled only
      {HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {HALOGEN_BINDING_ACCUMULATION_MS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  layout_ = make_set_layout(core_.ctx, bindings, core_.multisampled() ? 2 : 1);
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, core_.gbuffer_layout, layout_}, 0);
  set_ = core_.allocate_set(layout_);
  for (const bool after : {false, core_.multisampled()}) {
    pipeline(GBufferView::final_image, true, after);
    if (has_external_format()) pipeline(GBufferView::final_image, false, after);
  }
}

VkPipeline OutputPass::pipeline(GBufferView view, bool offscreen, bool after_tone_map) {
  const bool after = view == GBufferView::final_image && after_tone_map;
  OwnedPipeline& pso = after ? after_tone_map_[offscreen ? 1 : 0] : pipelines_[offscreen ? 1 : 0][static_cast<std::size_t>(view)];
  if (pso) return pso;
  GraphicsPipelineDesc out;
  out.layout = pipeline_layout_;
  out.vertex_shader = "fullscreen.vert";
  out.fragment_shader = after ? "output_ms.frag" : "output.frag";
  out.specialization = {0, static_cast<uint32_t>(view)};  // [0]: the precision, set by make_pipeline
  out.color_formats = {offscreen ? kOutputFormat : core_.desc.external_format};
  out.cull = VK_CULL_MODE_NONE;
  pso = core_.make_pipeline(out);
  return pso;
}

void OutputPass::write_target_descriptors() {
  core_.write_image_descriptor(set_, HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, core_.point_sampler,
                               core_.resolved(0).view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  if (core_.multisampled())
    core_.write_image_descriptor(set_, HALOGEN_BINDING_ACCUMULATION_MS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                 core_.point_sampler, core_.gbuffer[0].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void OutputPass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        // output.frag reads every G-buffer target (the debug views), resolved when multisampled.
        for (ResourceId rt : f.resolved) b.use(rt, use::sampled);
        b.use(f.resolved_depth, use::depth_sampled);
        if (core_.resolves_after_tone_map()) b.use(f.gbuffer[0], use::sampled);
        b.use(f.display, use::color_write);
        b.side_effects();
        b.has_work(!f.post_writes_display, "post-processing writes the display");
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void OutputPass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  // Nothing on screen but the background (no geometry, no weapon, no sky): the output is one
  // colour, so the target is cleared to it instead of running the full-screen shader, which
  // costs as much as a full-screen light on lavapipe. Only for the sRGB offscreen target, whose
  // clear encodes the linear colour exactly as the shader's write does.
  const bool background_only = frame.opaque.empty() && frame.weapon.empty() && !frame.sky.enabled &&
                               f.settings->view == GBufferView::final_image && f.offscreen;
  begin_color_target(cmd, f.display_view, f.w, f.h,
                     background_only ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                     {{std::clamp(frame.background.x, 0.0f, 1.0f), std::clamp(frame.background.y, 0.0f, 1.0f),
                       std::clamp(frame.background.z, 0.0f, 1.0f), 1.0f}});
  if (!background_only) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline(f.settings->view, f.offscreen, core_.resolves_after_tone_map()));
    VkDescriptorSet sets[] = {core_.frame_set(), core_.resolved_set(), set_};
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 3, sets, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
