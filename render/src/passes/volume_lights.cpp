// See light_methods.h: the volume meshes, the talk's stencil volumes and the full-screen baseline.
#include <algorithm>

#include "halogen/render/vk_check.h"
#include "passes/light_methods.h"

namespace halogen::render {
namespace {

// The stencil wraps after Core::stencil_refs() lights: cleared before the next light marks
// (multisampled, its low seven bits reset by a draw, in an instance with RT0 or without, after
// which the world's depth range is set again).
void clear_stencil_on_wrap(const Core& core, VkCommandBuffer cmd, uint32_t light, bool with_rt0) {
  if (light == 0 || light % core.stencil_refs() != 0) return;
  if (core.multisampled()) {
    core.reset_stencil(cmd, with_rt0);
    set_viewport(cmd, core.frame.w, core.frame.h, DepthRange::world, core.reversed_z);
    return;
  }
  const uint32_t w = core.frame.w, h = core.frame.h;
  VkClearAttachment clear{VK_IMAGE_ASPECT_STENCIL_BIT, 0, {}};
  clear.clearValue.depthStencil = {1.0f, 0};
  VkClearRect rect{{{0, 0}, {w, h}}, 0, 1};
  vkCmdClearAttachments(cmd, 1, &clear, 1, &rect);
}

}  // namespace

VolumeMeshes::VolumeMeshes(Core& core) : core_(core) {
  const VolumeMesh sphere = unit_sphere_volume(2);
  const VolumeMesh cone = unit_cone_volume(16);
  std::vector<glm::vec3> verts = sphere.vertices;
  verts.insert(verts.end(), cone.vertices.begin(), cone.vertices.end());
  std::vector<uint16_t> idx = sphere.indices;
  idx.insert(idx.end(), cone.indices.begin(), cone.indices.end());
  sphere_index_count_ = static_cast<uint32_t>(sphere.indices.size());
  cone_first_index_ = sphere_index_count_;
  cone_index_count_ = static_cast<uint32_t>(cone.indices.size());
  cone_vertex_offset_ = static_cast<int32_t>(sphere.vertices.size());
  vertices_ = upload_buffer(core_.ctx, std::as_bytes(std::span(verts)), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  indices_ = upload_buffer(core_.ctx, std::as_bytes(std::span(idx)), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
}

void VolumeMeshes::bind(VkCommandBuffer cmd) const {
  const VkBuffer vb = vertices_.handle();
  const VkDeviceSize zero = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT16);
  core_.bind_lighting_sets(cmd);
}

void VolumeMeshes::draw(VkCommandBuffer cmd, const LightDraw& ld) const {
  vkCmdPushConstants(cmd, core_.light_pipeline_layout, kVertexFragment, 0, sizeof ld.push, &ld.push);
  if (ld.cone)
    vkCmdDrawIndexed(cmd, cone_index_count_, 1, cone_first_index_, cone_vertex_offset_, 0);
  else
    vkCmdDrawIndexed(cmd, sphere_index_count_, 1, 0, 0, 0);
}

StencilVolumes::StencilVolumes(Core& core, LightList& list, ShadowMaps& shadows, VolumeMeshes& volumes)
    : core_(core), list_(list), shadows_(shadows), volumes_(volumes) {
  // Light volumes (the talk's "Determine lit pixels" and "Shade lit pixels").
  GraphicsPipelineDesc vol;
  vol.layout = core_.light_pipeline_layout;
  vol.vertex_shader = "light_volume.vert";
  vol.vertex_bindings = {{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
  vol.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  vol.depth_format = core_.depth_format;
  vol.stencil_format = core_.depth_format;
  vol.samples = core_.sample_bits;
  vol.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // volume meshes are CCW seen from outside
  vol.depth_clamp = true;
  vol.depth_test = true;
  // The light's value: all eight bits, or multisampled the seven beside the edge bit.
  const uint32_t bits = core_.light_stencil_mask();
  const VkStencilOpState keep_equal{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_EQUAL,
                                    bits, 0x00, 0};
  const VkStencilOpState mark{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS,
                              0xFF, bits, 0};
  // Mark: back faces, depth test GREATER, write the light's value where the depth test passes.
  // (The talk says GREATER_EQUAL. With depth clamp, back faces beyond the far plane land on
  // exactly 1.0, the cleared sky depth, and GREATER_EQUAL would mark the sky; a surface lying
  // exactly on the back face is at the attenuation's zero, so strict costs nothing.)
  GraphicsPipelineDesc marking = vol;
  marking.cull = VK_CULL_MODE_FRONT_BIT;
  marking.depth_compare = VK_COMPARE_OP_GREATER;
  marking.stencil_test = true;
  marking.stencil_front = marking.stencil_back = mark;
  mark_ = core_.make_pipeline(marking);
  // The lighting pass renders into RT0 with the depth-stencil attached; marking there needs a
  // pipeline with the same attachments (RT0 attached, never written).
  marking.color_formats = {core_.accumulation_format};
  marking.blend = {VkPipelineColorBlendAttachmentState{}};
  mark_in_lighting_ = core_.make_pipeline(marking);
  for (int mode = 0; mode < 3; ++mode) {
    GraphicsPipelineDesc d = vol;
    if (mode == int(VolumeMode::inside)) {  // near plane may cut front faces: back faces, GREATER
      d.cull = VK_CULL_MODE_FRONT_BIT;
      d.depth_compare = VK_COMPARE_OP_GREATER;
    } else {
      d.cull = VK_CULL_MODE_BACK_BIT;
      d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    }
    if (mode == int(VolumeMode::marked)) {
      d.stencil_test = true;
      d.stencil_front = d.stencil_back = keep_equal;
    }
    query_[mode] = core_.make_pipeline(d);  // no colour, no writes
    d.fragment_shader = "local_light.frag";
    d.color_formats = {core_.accumulation_format};
    d.blend = {additive_blend()};
    shade_[mode] = core_.make_rate_pipelines(d);
  }
}

void StencilVolumes::prepare() {
  const auto lights = static_cast<uint32_t>(core_.frame.desc->lights.size());
  PerFrameData& pf = *per_frame_;
  if (lights > pf.capacity || !pf.occlusion) {
    pf.capacity = std::max({lights, pf.capacity * 2, 64u});
    pf.occlusion = core_.make_query_pool(VK_QUERY_TYPE_OCCLUSION, (core_.multisampled() ? 2 : 1) * pf.capacity);
    VkBufferUsageFlags usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    if (core_.ctx.info().conditional_rendering) usage |= VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT;
    pf.predicates = Buffer(core_.ctx, sizeof(uint32_t) * pf.capacity, usage, false);
    // Light i's shading draws' invocations at [i], its shadow map's at [capacity + i]: the
    // shading counts, every light's, read back in one call.
    if (core_.observes())
      pf.statistics = core_.make_query_pool(VK_QUERY_TYPE_PIPELINE_STATISTICS, 2 * pf.capacity, Core::kObservedStatistics);
  }
  pf.ran_query = false;
  pf.observed = false;
}

void StencilVolumes::reset_queries(VkCommandBuffer cmd) const {
  const auto lights = static_cast<uint32_t>(core_.frame.desc->lights.size());
  if (lights == 0) return;
  vkCmdResetQueryPool(cmd, per_frame_->occlusion, 0, lights);
  if (core_.multisampled()) vkCmdResetQueryPool(cmd, per_frame_->occlusion, per_frame_->capacity, lights);
  if (per_frame_->statistics) {
    vkCmdResetQueryPool(cmd, per_frame_->statistics, 0, lights);
    vkCmdResetQueryPool(cmd, per_frame_->statistics, per_frame_->capacity, lights);
  }
}

bool StencilVolumes::conditional() const {
  return core_.frame.settings->conditional_rendering && core_.conditional_rendering();
}

void StencilVolumes::QueryPass::add(PassContext& pc) {
  const FrameState& f = m_.core_.frame;
  const bool active = f.method == &m_ || f.method->kind() == LightingMethod::adaptive;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(f.depth, use::depth_read_stencil_write);
        b.use(f.predicates, use::transfer_write);
        b.has_work(active && !f.volume_lights.empty(),
                   active && f.light_count > 0 ? "every light tiled" : idle_lights_reason(f, active));
      },
      [this](VkCommandBuffer cmd) { m_.record_query(cmd); });
}

void StencilVolumes::record_query(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  VkRenderingAttachmentInfo depth_read = core_.depth_read();
  VkRenderingAttachmentInfo stencil_clear = depth_read;
  if (!core_.multisampled()) stencil_clear.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;  // else the reset draw below
  stencil_clear.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo qi{VK_STRUCTURE_TYPE_RENDERING_INFO};
  qi.renderArea = {{0, 0}, {f.w, f.h}};
  qi.layerCount = 1;
  qi.pDepthAttachment = &depth_read;
  qi.pStencilAttachment = &stencil_clear;
  vkCmdBeginRendering(cmd, &qi);
  if (core_.multisampled()) core_.reset_stencil(cmd, false);  // the edge bits stay
  set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  volumes_.bind(cmd);
  const VkQueryControlFlags precise = core_.ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0;
  PerFrameData& pf = *per_frame_;
  // Query k, predicate k and stencil value k belong to the k-th light the volumes shade.
  const auto count = static_cast<uint32_t>(f.volume_lights.size());
  for (uint32_t k = 0; k < count; ++k) {
    const LightDraw& ld = f.lights[f.volume_lights[k]];
    clear_stencil_on_wrap(core_, cmd, k, false);
    if (ld.mode == VolumeMode::marked) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mark_);
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, core_.stencil_ref(k));
      volumes_.draw(cmd, ld);
    }
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, query_[int(ld.mode)]);
    vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, core_.stencil_ref(k));
    vkCmdBeginQuery(cmd, pf.occlusion, k, precise);
    volumes_.draw(cmd, ld);
    vkCmdEndQuery(cmd, pf.occlusion, k);
  }
  vkCmdEndRendering(cmd);
  // The query results become the predicates of conditional rendering (the graph orders the copy
  // before the lighting pass reads them).
  core_.copy_queries(cmd, pf.occlusion, 0, count, pf.predicates.handle());
  pf.ran_query = true;
  pf.lights = f.volume_lights;  // read_results() runs after the next frames' prepare
  // What the CPU decided per light; read_results() adds what the queries counted, once the
  // frame has finished (the frame description may be gone by then). Lights the tiled pass
  // shades (adaptive) keep queried false.
  FrameStats& stats = *f.stats;
  stats.lights.assign(f.light_count, LightStats{});
  for (uint32_t i = 0; i < f.light_count; ++i) {
    LightStats& ls = stats.lights[i];
    ls.shadowed = f.lights[i].shadow >= 0;
    ls.shadow_strength = f.lights[i].shadow_strength;
  }
  for (uint32_t i : f.tiled_lights) stats.lights[i].tiled = true;
  for (uint32_t i : f.volume_lights) {
    LightStats& ls = stats.lights[i];
    ls.queried = true;
    ls.marked = f.lights[i].mode == VolumeMode::marked;
    ls.camera_inside = f.lights[i].mode == VolumeMode::inside;
  }
  pf.conditional = conditional();
}

void StencilVolumes::declare_lighting(PassBuilder& b) {
  if (conditional()) b.use(core_.frame.predicates, use::predicate);
}

void StencilVolumes::record_lighting(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  FrameStats& stats = *f.stats;
  const bool predicated = conditional();
  const VkQueryPool statistics = per_frame_->statistics;
  per_frame_->observed = statistics != VK_NULL_HANDLE;
  const VkQueryControlFlags precise = core_.ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0;
  volumes_.bind(cmd);
  set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  for (uint32_t k = 0; k < f.volume_lights.size(); ++k) {
    const uint32_t i = f.volume_lights[k];
    const LightDraw& ld = f.lights[i];
    VkConditionalRenderingBeginInfoEXT predicate{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
    predicate.buffer = per_frame_->predicates.handle();
    predicate.offset = sizeof(uint32_t) * k;
    if (ld.shadow >= 0) {  // "If light contributes to screen: render shadow map", then shade
      vkCmdEndRendering(cmd);
      if (statistics) vkCmdBeginQuery(cmd, statistics, per_frame_->capacity + k, 0);
      shadows_.render_list(cmd, ld.shadow, predicated ? &predicate : nullptr);
      if (statistics) vkCmdEndQuery(cmd, statistics, per_frame_->capacity + k);
      attachment_barrier(cmd);  // RT0 and stencil stored before the shadow map, loaded now
      core_.begin_lighting(cmd, false);
      set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
      volumes_.bind(cmd);
      stats.shadow_maps += 1;
    }
    clear_stencil_on_wrap(core_, cmd, k, true);
    if (statistics) vkCmdBeginQuery(cmd, statistics, k, 0);
    if (predicated) core_.ctx.cmd_begin_conditional_rendering(cmd, &predicate);
    vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, core_.stencil_ref(k));
    if (ld.mode == VolumeMode::marked) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mark_in_lighting_);
      volumes_.draw(cmd, ld);
    }
    // Multisampled, the samples the per-sample pipeline shaded are counted (the edge pixels the
    // light reached): the rest of its pixels it shaded once.
    // (MsaaLighting::talk shades none on its own: its query is ended empty, read as 0.)
    bool counted = false;
    core_.draw_at_rates(cmd, shade_[int(ld.mode)], core_.stencil_ref(k), [&](bool per_sample) {
      if (per_sample) vkCmdBeginQuery(cmd, per_frame_->occlusion, per_frame_->capacity + k, precise);
      volumes_.draw(cmd, ld);
      if (per_sample) vkCmdEndQuery(cmd, per_frame_->occlusion, per_frame_->capacity + k);
      counted = counted || per_sample;
    });
    if (core_.multisampled() && !counted) {
      vkCmdBeginQuery(cmd, per_frame_->occlusion, per_frame_->capacity + k, precise);
      vkCmdEndQuery(cmd, per_frame_->occlusion, per_frame_->capacity + k);
    }
    if (predicated) core_.ctx.cmd_end_conditional_rendering(cmd);
    if (statistics) vkCmdEndQuery(cmd, statistics, k);
    if (const int32_t wl = list_.weapon_index[i]; wl >= 0) {  // the same light over the weapon
      const LightDraw& wd = list_.weapon_draws[wl];
      set_viewport(cmd, f.w, f.h, DepthRange::weapon, core_.reversed_z);
      vkCmdSetScissor(cmd, 0, 1, &list_.weapon_scissor);
      core_.draw_at_rates(cmd, shade_[int(wd.mode)], core_.stencil_ref(k), [&](bool) { volumes_.draw(cmd, wd); });
      set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);  // and the whole scissor again
      stats.weapon_lights += 1;
    }
  }
}

void StencilVolumes::read_results(FrameStats& stats) {
  const PerFrameData& pf = *per_frame_;
  if (!pf.ran_query) return;
  const auto n = static_cast<uint32_t>(pf.lights.size());  // query k: light pf.lights[k]
  std::vector<uint64_t> samples(n);
  HALOGEN_VK(vkGetQueryPoolResults(core_.ctx.device(), pf.occlusion, 0, n, samples.size() * sizeof(uint64_t),
                                   samples.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  std::vector<uint64_t> per_sample(core_.multisampled() ? n : 0);
  if (!per_sample.empty())
    HALOGEN_VK(vkGetQueryPoolResults(core_.ctx.device(), pf.occlusion, pf.capacity, n, per_sample.size() * sizeof(uint64_t),
                                     per_sample.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (uint32_t k = 0; k < n; ++k) {
    LightStats& ls = stats.lights[pf.lights[k]];
    if (!per_sample.empty()) ls.pixels_per_sample = per_sample[k] / core_.samples;
    ls.lit_samples = samples[k];
    ls.lit_pixels = samples[k] / core_.samples;
    ls.lit_nothing = pf.conditional && samples[k] == 0;
    if (ls.shadowed && ls.lit_nothing) stats.shadow_maps_lit_nothing += 1;
    stats.lights_lit_nothing += samples[k] == 0 ? 1 : 0;
    stats.pixels_shaded += ls.lit_pixels;
  }
  if (!pf.observed) return;
  // What the device ran: each light's shading, and its shadow map where it has one.
  stats.observed = true;
  const std::vector<std::array<uint64_t, 2>> shading = core_.read_statistics(pf.statistics, 0, n);
  for (uint32_t k = 0; k < n; ++k) {
    LightStats& ls = stats.lights[pf.lights[k]];
    ls.shading_vertices = shading[k][0];
    ls.shading_fragments = shading[k][1];
    // One at a time: a light without a shadow map never began its query.
    if (ls.shadowed) ls.shadow_vertices = core_.read_statistics(pf.statistics, pf.capacity + k, 1)[0][0];
  }
}

FullScreenLights::FullScreenLights(Core& core, ShadowMaps& shadows, VolumeMeshes& volumes)
    : core_(core), shadows_(shadows), volumes_(volumes) {
  pipeline_ = core_.make_rate_pipelines(core_.fullscreen_light_desc("local_light.frag"));
}

void FullScreenLights::record_lighting(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  volumes_.bind(cmd);  // the lighting sets (no volume is drawn)
  for (uint32_t i = 0; i < f.light_count; ++i) {
    const LightDraw& ld = f.lights[i];
    if (ld.shadow >= 0) {  // its shadow map first, as with volumes (no query to skip it)
      vkCmdEndRendering(cmd);
      shadows_.render_list(cmd, ld.shadow, nullptr);
      attachment_barrier(cmd);
      core_.begin_lighting(cmd, false);
      set_viewport(cmd, f.w, f.h);
      volumes_.bind(cmd);
      f.stats->shadow_maps += 1;
    }
    vkCmdPushConstants(cmd, core_.light_pipeline_layout, kVertexFragment, 0, sizeof ld.push, &ld.push);
    core_.draw_at_rates(cmd, pipeline_, 0, [&](bool) { vkCmdDraw(cmd, 3, 1, 0, 0); });
  }
}

}  // namespace halogen::render
