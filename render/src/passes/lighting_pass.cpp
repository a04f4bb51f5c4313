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
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  pipeline_layout_ =
      make_pipeline_layout(core_.ctx, {core_.frame_layout, core_.gbuffer_layout, layout_}, sizeof(uint32_t));
  set_ = core_.allocate_set(layout_);
  GraphicsPipelineDesc out;
  out.layout = pipeline_layout_;
  out.vertex_shader = "fullscreen.vert";
  out.fragment_shader = "output.frag";
  out.color_formats = {kOutputFormat};
  out.cull = VK_CULL_MODE_NONE;
  pipeline_ = core_.make_pipeline(out);
  if (core_.desc.external_format != VK_FORMAT_UNDEFINED) {
    out.color_formats = {core_.desc.external_format};
    external_pipeline_ = core_.make_pipeline(out);
  }
}

void OutputPass::write_target_descriptors() {
  core_.write_image_descriptor(set_, HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, core_.point_sampler,
                               core_.gbuffer[0].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void OutputPass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        // output.frag reads every G-buffer target (the debug views).
        for (ResourceId rt : f.gbuffer) b.use(rt, use::sampled);
        b.use(f.depth, use::depth_sampled);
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
  VkRenderingAttachmentInfo out = color_attachment(
      f.display_view, background_only ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE,
      {{std::clamp(frame.background.x, 0.0f, 1.0f), std::clamp(frame.background.y, 0.0f, 1.0f),
        std::clamp(frame.background.z, 0.0f, 1.0f), 1.0f}});
  VkRenderingInfo oi{VK_STRUCTURE_TYPE_RENDERING_INFO};
  oi.renderArea = {{0, 0}, {f.w, f.h}};
  oi.layerCount = 1;
  oi.colorAttachmentCount = 1;
  oi.pColorAttachments = &out;
  vkCmdBeginRendering(cmd, &oi);
  if (!background_only) {
    set_viewport(cmd, f.w, f.h);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, f.offscreen ? pipeline_.get() : external_pipeline_.get());
    VkDescriptorSet sets[] = {core_.frame_set(), core_.gbuffer_set(), set_};
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 3, sets, 0, nullptr);
    const auto view_mode = static_cast<uint32_t>(f.settings->view);
    vkCmdPushConstants(cmd, pipeline_layout_, kVertexFragment, 0, sizeof view_mode, &view_mode);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
