// See msaa_pass.h.
#include "passes/msaa_pass.h"

#include <initializer_list>
#include <string>

#include "halogen/render/error.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {

GBufferResolvePass::GBufferResolvePass(Core& core) : core_(core) {
  if (!core_.multisampled()) return;
  GraphicsPipelineDesc d;
  d.layout = core_.light_pipeline_layout;  // the frame set and the (multisampled) lighting set
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = "gbuffer_resolve.frag";
  d.color_formats = {core_.normal_format, kMotionSpecFormat, kAlbedoFormat};
  d.depth_format = d.stencil_format = core_.depth_format;
  d.cull = VK_CULL_MODE_NONE;
  d.depth_test = true;  // gl_FragDepth, everywhere
  d.depth_write = true;
  d.depth_compare = VK_COMPARE_OP_ALWAYS;
  pipeline_ = core_.make_pipeline(d);
}

void GBufferResolvePass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (uint32_t i = 1; i < kGBufferTargets; ++i) b.use(f.gbuffer[i], use::sampled).use(f.resolved[i], use::color_write);
        b.use(f.depth, use::depth_sampled);
        b.use(f.resolved_depth, use::depth_stencil_write);
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void GBufferResolvePass::record(VkCommandBuffer cmd) const {
  const FrameState& f = core_.frame;
  std::array<VkRenderingAttachmentInfo, kGBufferTargets - 1> targets;
  for (uint32_t i = 1; i < kGBufferTargets; ++i)
    targets[i - 1] = color_attachment(core_.resolved(i).view(), VK_ATTACHMENT_LOAD_OP_DONT_CARE, {});
  const VkRenderingAttachmentInfo depth =
      depth_attachment(core_.resolved_depth().view(), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                       VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE, core_.far_depth);
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {f.w, f.h}};
  info.layerCount = 1;
  info.colorAttachmentCount = static_cast<uint32_t>(targets.size());
  info.pColorAttachments = targets.data();
  info.pDepthAttachment = info.pStencilAttachment = &depth;
  vkCmdBeginRendering(cmd, &info);
  set_viewport(cmd, f.w, f.h);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  core_.bind_lighting_sets(cmd);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

EdgePass::EdgePass(Core& core) : core_(core) {
  if (!core_.multisampled()) return;
  GraphicsPipelineDesc d;
  d.layout = core_.light_pipeline_layout;  // the multisampled lighting set; thresholds as push constants
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = "msaa_edges.frag";  // once per pixel, every sample read
  d.samples = core_.sample_bits;
  d.depth_format = d.stencil_format = core_.depth_format;
  d.cull = VK_CULL_MODE_NONE;
  d.stencil_test = true;
  d.stencil_front = d.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                      VK_COMPARE_OP_ALWAYS, 0x00, kEdgeStencil, 0};  // reference: record()
  pipeline_ = core_.make_pipeline(d);
  core_.for_each_slot([&] { per_frame_->query = core_.make_query_pool(VK_QUERY_TYPE_OCCLUSION, 1); });
}

void EdgePass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  const RendererSettings& s = *f.settings;
  struct Threshold {
    const char* setting;
    float value, lowest;  // and at most 1 (a relative depth, a cosine, a material difference)
  };
  for (const Threshold& t : {Threshold{"msaa_edge_depth", s.msaa_edge_depth, 0.0f},
                             Threshold{"msaa_edge_normal", s.msaa_edge_normal, -1.0f},
                             Threshold{"msaa_edge_material", s.msaa_edge_material, 0.0f}})
    if (!(t.value >= t.lowest && t.value <= 1.0f))  // NaN fails too
      throw Error(std::string("renderer settings: ") + t.setting + " is " + std::to_string(t.value) + ", outside " +
                  (t.lowest < 0.0f ? "-1..1" : "0..1"));
  if (s.msaa_lighting >= MsaaLighting::count)
    throw Error("renderer settings: msaa_lighting is " + std::to_string(int(s.msaa_lighting)) + ", not a scheme");
  if (s.msaa_lighting == MsaaLighting::talk && !core_.ctx.info().post_depth_coverage)
    throw Error("renderer settings: msaa_lighting talk needs VK_EXT_post_depth_coverage, which device '" +
                core_.ctx.info().name + "' lacks");
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (uint32_t i = 1; i < kGBufferTargets; ++i) b.use(f.gbuffer[i], use::sampled);
        b.use(f.depth, use::depth_read_stencil_write);
        b.has_work(f.has_geometry, "no geometry");
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
  per_frame_->ran = false;
}

void EdgePass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  PerFrameData& pf = *per_frame_;
  vkCmdResetQueryPool(cmd, pf.query, 0, 1);
  VkRenderingAttachmentInfo stencil = core_.depth_read();
  stencil.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {f.w, f.h}};
  info.layerCount = 1;
  const VkRenderingAttachmentInfo depth = core_.depth_read();
  info.pDepthAttachment = &depth;
  info.pStencilAttachment = &stencil;
  vkCmdBeginRendering(cmd, &info);
  set_viewport(cmd, f.w, f.h);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, kEdgeStencil);  // dynamic state
  core_.bind_lighting_sets(cmd);
  const RendererSettings& s = *f.settings;
  const glm::vec4 thresholds(s.msaa_edge_depth, s.msaa_edge_normal, s.msaa_edge_material, 0.0f);
  vkCmdPushConstants(cmd, core_.light_pipeline_layout, kVertexFragment, 0, sizeof thresholds, &thresholds);
  vkCmdBeginQuery(cmd, pf.query, 0, core_.ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndQuery(cmd, pf.query, 0);
  vkCmdEndRendering(cmd);
  pf.ran = true;
  pf.pixels = double(f.w) * double(f.h);
}

void EdgePass::read_results(FrameStats& stats) const {
  const PerFrameData& pf = *per_frame_;
  if (!pf.ran) return;
  uint64_t samples = 0;
  HALOGEN_VK(vkGetQueryPoolResults(core_.ctx.device(), pf.query, 0, 1, sizeof samples, &samples, sizeof samples,
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  stats.msaa_edge_pixels = samples / core_.samples;  // a marked pixel has all its samples marked
  stats.msaa_edge_share = double(stats.msaa_edge_pixels) / pf.pixels;
}

AccumulationResolvePass::AccumulationResolvePass(Core& core) : core_(core) {
  if (!core_.multisampled()) return;
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, layout_}, 0);
  set_ = core_.allocate_set(layout_);
  GraphicsPipelineDesc d;
  d.layout = pipeline_layout_;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = "accumulation_resolve.frag";
  d.color_formats = {core_.accumulation_format};
  d.cull = VK_CULL_MODE_NONE;
  pipeline_ = core_.make_pipeline(d);
}

void AccumulationResolvePass::write_target_descriptors() {
  if (!core_.multisampled()) return;
  core_.write_image_descriptor(set_, HALOGEN_BINDING_ACCUMULATION, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                               core_.point_sampler, core_.gbuffer[0].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void AccumulationResolvePass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  pc.graph.add_pass(
      name(), [&](PassBuilder& b) { b.use(f.gbuffer[0], use::sampled).use(f.resolved[0], use::color_write); },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void AccumulationResolvePass::record(VkCommandBuffer cmd) const {
  const FrameState& f = core_.frame;
  begin_color_target(cmd, core_.resolved(0).view(), f.w, f.h, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  const VkDescriptorSet sets[] = {core_.frame_set(), set_};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 2, sets, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
