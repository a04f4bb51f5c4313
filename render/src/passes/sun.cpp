// See sun.h.
#include "passes/sun.h"

#include <cstring>

#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

shader::SkyData sky_data(const FrameDescription& frame) {
  shader::SkyData d{};
  d.zenith = glm::vec4(frame.sky.zenith, 0.0f);
  d.horizon = glm::vec4(frame.sky.horizon, 0.0f);
  d.ground = glm::vec4(frame.sky.ground, 0.0f);
  d.sun_direction = glm::vec4(0.0f, 1.0f, 0.0f, 2.0f);  // w > 1: no disc
  if (!frame.suns.empty() && frame.sky.sun_disc > 0.0f) {
    const DirectionalLight& sun = frame.suns[0];
    d.sun_direction = glm::vec4(-glm::normalize(sun.direction), std::cos(frame.sky.sun_disc));
    d.sun_color = glm::vec4(sun.color * sun.intensity, 0.0f);
  }
  return d;
}

}  // namespace

Sun::Sun(Core& core, ShadowMaps& shadows) : core_(core), shadows_(shadows) {
  GraphicsPipelineDesc sun = core_.fullscreen_light_desc("sun.frag");
  GraphicsPipelineDesc marked = sun;
  marked.stencil_test = true;
  marked.stencil_front = marked.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP,
                                                VK_COMPARE_OP_EQUAL, 0xFF, 0x00, 0};
  for (int cascades = 0; cascades < 2; ++cascades) {
    sun.fragment_shader = marked.fragment_shader = cascades ? "sun_cascades.frag" : "sun.frag";
    sun_[cascades] = core_.make_rate_pipelines(sun);
    sun_marked_[cascades] = core_.make_rate_pipelines(marked);
  }
  GraphicsPipelineDesc mark = sun;
  mark.fragment_shader = core_.gbuffer_reader("sun_mark.frag");
  mark.blend = {VkPipelineColorBlendAttachmentState{}};  // RT0 attached, not written
  mark.stencil_test = true;
  mark.stencil_front = mark.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                            VK_COMPARE_OP_ALWAYS, 0xFF, core_.light_stencil_mask(), 0};
  mark_ = core_.make_pipeline(mark);
  GraphicsPipelineDesc reach = mark;  // the same test, counted by a query, nothing written
  reach.stencil_test = false;
  reach_ = core_.make_pipeline(reach);
  GraphicsPipelineDesc sky = sun;  // the same triangle on the far plane: EQUAL finds the sky
  sky.fragment_shader = "sky.frag";  // reads no G-buffer: at the pixel rate it fills every sky sample
  sky.blend = {VkPipelineColorBlendAttachmentState{
      VK_FALSE, {}, {}, {}, {}, {}, {},
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT}};
  sky.depth_compare = VK_COMPARE_OP_EQUAL;
  sky_ = core_.make_pipeline(sky);

  cascade_map_ = shadows_.make_map(kShadowSize, VK_IMAGE_USAGE_TRANSFER_SRC_BIT);  // read_cascade_map()
  core_.for_each_slot([&] {
    PerFrameData& pf = *per_frame_;
    pf.mark_query = core_.make_query_pool(VK_QUERY_TYPE_OCCLUSION, 1);
    if (core_.observes())
      pf.cascade_statistics = core_.make_query_pool(VK_QUERY_TYPE_PIPELINE_STATISTICS, 1, Core::kObservedStatistics);
    pf.reach_query = core_.make_query_pool(VK_QUERY_TYPE_OCCLUSION, 1);
    if (core_.ctx.info().conditional_rendering)
      pf.predicate = Buffer(core_.ctx, sizeof(uint32_t),
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT, false);
    pf.shadow_buffer = Buffer(core_.ctx, sizeof(shader::SunShadowData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    core_.for_each_lighting_set([&](VkDescriptorSet set) {
      core_.write_image_descriptor(set, HALOGEN_BINDING_CASCADE_MAP, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                   core_.shadow_sampler, cascade_map_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      core_.write_buffer_descriptor(set, HALOGEN_BINDING_SUN_SHADOW, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, pf.shadow_buffer,
                                    sizeof(shader::SunShadowData));
    });
  });
}

bool Sun::has_casters(const SunShadow& sun) {
  for (uint32_t c = 0; c < sun.count && c < kMaxCascades; ++c)
    if (!sun.parts[c].empty()) return true;
  return false;
}

bool Sun::shadowed() const { return core_.frame.has_geometry && has_casters(core_.frame.desc->sun_shadow); }

bool Sun::conditional() const {
  const RendererSettings& s = *core_.frame.settings;
  return shadowed() && s.sun_stencil && s.conditional_rendering && core_.conditional_rendering();
}

void Sun::write(const FrameDescription& frame, const RendererSettings& settings) {
  const SunShadow& sun = frame.sun_shadow;
  const glm::mat4 inv_view = glm::inverse(frame.view.view);
  shader::SunShadowData sd{};
  for (uint32_t c = 0; c < sun.count; ++c) {
    sd.view_to_cascade_clip[c] = sun.view_proj[c] * inv_view;
    sd.split_far[c] = sun.split_far[c];
    sd.normal_offset[c] = settings.shadow_normal_offset_texels * sun.texel_world[c];
  }
  if (has_casters(sun)) {  // the shadow fades out over the last tenth of the last cascade
    const float end = sun.split_far[sun.count - 1];
    sd.params = glm::vec4(float(sun.count), 0.9f * end, 1.0f / std::max(0.1f * end, 1e-4f), 1.0f / float(kCascadeSize));
  }
  std::memcpy(per_frame_->shadow_buffer.mapped(), &sd, sizeof sd);
  per_frame_->ran_reach = per_frame_->ran_mark = per_frame_->ran_cascades = false;
}

void Sun::add_passes(PassContext& pc) {
  const FrameState& f = core_.frame;
  const char* idle = !f.has_geometry ? "no geometry" : "no caster in any cascade";
  pc.graph.add_pass(
      "sun_reach",
      [&](PassBuilder& b) {
        b.use(f.gbuffer[0], use::color_blend);  // attached, not written
        b.use(f.gbuffer[3], use::sampled);      // sun occlusion
        b.use(f.depth, use::depth_read_stencil_write);
        b.use(f.sun_predicate, use::transfer_write);
        b.has_work(conditional(), shadowed() ? "the cascades are not predicated (settings or device)" : idle);
      },
      [this](VkCommandBuffer cmd) { record_reach(cmd); });
  pc.graph.add_pass(
      "sun_shadow",
      [&](PassBuilder& b) {
        b.use(f.cascade_map, use::shadow_write);
        if (conditional()) b.use(f.sun_predicate, use::predicate);
        b.has_work(shadowed(), idle);
      },
      [this](VkCommandBuffer cmd) { record_cascades(cmd); });
}

void Sun::reset_queries(VkCommandBuffer cmd) const {
  vkCmdResetQueryPool(cmd, per_frame_->mark_query, 0, 1);
  vkCmdResetQueryPool(cmd, per_frame_->reach_query, 0, 1);
  if (per_frame_->cascade_statistics) vkCmdResetQueryPool(cmd, per_frame_->cascade_statistics, 0, 1);
}

void Sun::record_reach(VkCommandBuffer cmd) {
  const VkRenderingAttachmentInfo depth_read = core_.depth_read();
  core_.begin_rt0_pass(cmd, &depth_read);
  set_viewport(cmd, core_.frame.w, core_.frame.h);
  core_.bind_lighting_sets(cmd);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, reach_);
  PerFrameData& pf = *per_frame_;
  vkCmdBeginQuery(cmd, pf.reach_query, 0, 0);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndQuery(cmd, pf.reach_query, 0);
  vkCmdEndRendering(cmd);
  core_.copy_queries(cmd, pf.reach_query, 0, 1, pf.predicate.handle());  // the graph orders it before sun_shadow
  pf.ran_reach = true;
}

void Sun::record_cascades(VkCommandBuffer cmd) {
  const SunShadow& sun = core_.frame.desc->sun_shadow;
  FrameStats& stats = *core_.frame.stats;
  const bool predicated = conditional();
  PerFrameData& pf = *per_frame_;
  if (pf.cascade_statistics) vkCmdBeginQuery(cmd, pf.cascade_statistics, 0, 0);  // what the device runs
  pf.ran_cascades = true;
  shadows_.begin_pass(cmd, cascade_map_);
  if (predicated) core_.begin_conditional(cmd, per_frame_->predicate.handle(), 0);  // the map is still cleared: all lit
  int bound = 0;
  for (uint32_t c = 0; c < sun.count; ++c) {
    VkViewport vp{float((c % 2) * kCascadeSize), float((c / 2) * kCascadeSize), float(kCascadeSize),
                  float(kCascadeSize), 0.0f, 1.0f};
    VkRect2D scissor{{int32_t((c % 2) * kCascadeSize), int32_t((c / 2) * kCascadeSize)}, {kCascadeSize, kCascadeSize}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    shadows_.draw(cmd, sun.parts[c], shadows_.cascade_first_draw(c), bound);
    stats.cascade_draws += static_cast<uint32_t>(sun.parts[c].size());
  }
  stats.cascades = sun.count;
  if (predicated) core_.ctx.cmd_end_conditional_rendering(cmd);
  ShadowMaps::end_pass(cmd);
  if (pf.cascade_statistics) vkCmdEndQuery(cmd, pf.cascade_statistics, 0);
}

bool Sun::lights_frame() const {
  const FrameDescription& frame = *core_.frame.desc;
  return (core_.frame.has_geometry && !frame.suns.empty()) || frame.sky.enabled;
}

void Sun::declare_lighting(PassBuilder& b) const { b.use(core_.frame.cascade_map, use::sampled); }

void Sun::record_lighting(VkCommandBuffer cmd) {
  const FrameDescription& frame = *core_.frame.desc;
  const RendererSettings& settings = *core_.frame.settings;
  if (frame.sky.enabled) {  // "The skybox is drawn here"
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sky_);
    const shader::SkyData push = sky_data(frame);
    vkCmdPushConstants(cmd, core_.light_pipeline_layout, kVertexFragment, 0, sizeof push, &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  if (!core_.frame.has_geometry || frame.suns.empty()) return;
  vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, kSunStencilRef);
  if (settings.sun_stencil) {  // "Stencil mark potentially lit pixels, use only sun occlusion"
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mark_);
    PerFrameData& pf = *per_frame_;
    vkCmdBeginQuery(cmd, pf.mark_query, 0, core_.ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndQuery(cmd, pf.mark_query, 0);
    pf.ran_mark = true;
  }
  const bool sun_shadowed = shadowed();
  for (std::size_t s = 0; s < frame.suns.size(); ++s) {
    const DirectionalLight& sun = frame.suns[s];
    const int cascades = sun_shadowed && frame.sun_shadow.sun == s ? 1 : 0;
    shader::SunLightData push{};
    const glm::vec3 to_light = -glm::normalize(glm::mat3(frame.view.view) * sun.direction);
    push.direction = glm::vec4(to_light, 0.0f);
    push.color = glm::vec4(sun.color * sun.intensity, 0.0f);
    vkCmdPushConstants(cmd, core_.light_pipeline_layout, kVertexFragment, 0, sizeof push, &push);
    // Unmarked: no stencil test at one sample, multisampled only the edge bit's.
    core_.draw_at_rates(cmd, settings.sun_stencil ? sun_marked_[cascades] : sun_[cascades],
                        settings.sun_stencil ? kSunStencilRef : 0u, [&](bool) { vkCmdDraw(cmd, 3, 1, 0, 0); });
  }
}

void Sun::read_results(FrameStats& stats) const {
  const VkDevice device = core_.ctx.device();
  const PerFrameData& pf = *per_frame_;
  if (pf.ran_reach) {
    uint64_t reach = 0;
    HALOGEN_VK(vkGetQueryPoolResults(device, pf.reach_query, 0, 1, sizeof(uint64_t), &reach, sizeof(uint64_t),
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    stats.cascades_lit_nothing = reach == 0;
  }
  if (pf.ran_cascades && pf.cascade_statistics) {
    stats.cascade_vertices = core_.read_statistics(pf.cascade_statistics, 0, 1)[0][0];
    stats.observed = true;
  }
  if (pf.ran_mark) {
    HALOGEN_VK(vkGetQueryPoolResults(device, pf.mark_query, 0, 1, sizeof(uint64_t), &stats.sun_marked_pixels,
                                     sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    stats.sun_marked_pixels /= core_.samples;  // the query counts samples
    stats.sun_stencil = true;
  }
}

}  // namespace halogen::render
