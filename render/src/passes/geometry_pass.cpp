// See geometry_pass.h.
#include "passes/geometry_pass.h"

#include "halogen/render/shared/gbuffer_encoding.h"
#include "passes/local_lighting.h"

namespace halogen::render {
namespace {

// gbuffer_main.glsl's kAlphaMask (constant 3): whether the fragment shader may discard.
void set_alpha_mask(GraphicsPipelineDesc& g, bool masked) {
  if (g.specialization.size() < 4) g.specialization.resize(4, 0u);
  g.specialization[3] = masked ? 1u : 0u;
}

}  // namespace

GeometryPass::GeometryPass(Core& core, PrebakedLight& prebaked) : core_(core), prebaked_(prebaked) {
  for (int masked = 0; masked < 2; ++masked)
    for (int skinned = 0; skinned < 2; ++skinned)
      for (int double_sided = 0; double_sided < 2; ++double_sided) {
        GraphicsPipelineDesc g = pipeline_desc(skinned, double_sided);
        set_alpha_mask(g, masked);
        pipeline_[masked][skinned][double_sided] = core_.make_pipeline(g);
      }
}

GraphicsPipelineDesc GeometryPass::pipeline_desc(bool skinned, bool double_sided) const {
  GraphicsPipelineDesc g;
  g.layout = core_.geometry_pipeline_layout;
  g.vertex_shader = skinned ? "gbuffer_skinned.vert" : "gbuffer.vert";
  g.fragment_shader = "gbuffer.frag";
  g.vertex_bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  g.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                         {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
                         {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, tangent)},
                         {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
  if (skinned) {  // last frame's skinned positions at binding 1 (motion vectors)
    g.vertex_bindings.push_back({1, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX});
    g.vertex_attributes.push_back({4, 1, VK_FORMAT_R32G32B32_SFLOAT, 0});
  }
  g.color_formats = {core_.accumulation_format, core_.normal_format, kMotionSpecFormat, kAlbedoFormat};
  g.samples = core_.sample_bits;
  g.depth_format = core_.depth_format;
  g.stencil_format = core_.depth_format;
  g.depth_test = true;
  g.depth_write = true;
  g.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  // glTF's front faces are counter-clockwise; the projection's Y flip keeps them so on screen
  // (Vulkan decides winding in framebuffer space, whose Y points down).
  g.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  g.dynamic_front_face = true;  // clockwise for mirrored parts (bind_draw)
  g.cull = double_sided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
  // Every surface writes the stencil: kDecalReceiverStencil or 0 (the reference, per draw).
  g.stencil_test = true;
  g.stencil_front = g.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                      VK_COMPARE_OP_ALWAYS, 0xFF, 0xFF, 0};
  return g;
}

void GeometryPass::make_variants(OwnedPipeline (&out)[2][2],
                                 const std::function<void(GraphicsPipelineDesc&)>& edit) const {
  for (int skinned = 0; skinned < 2; ++skinned)
    for (int double_sided = 0; double_sided < 2; ++double_sided) {
      GraphicsPipelineDesc g = pipeline_desc(skinned, double_sided);
      edit(g);
      out[skinned][double_sided] = core_.make_pipeline(g);
    }
}

VkPipeline GeometryPass::ibl_pipeline(bool masked, bool forward, bool skinned, bool double_sided) {
  const bool sh = prebaked_.sh();
  OwnedPipeline& pso = ibl_pipelines_[masked][forward][sh][skinned][double_sided];
  if (!pso) {
    GraphicsPipelineDesc g = pipeline_desc(skinned, double_sided);
    g.layout = prebaked_.pipeline_layout();
    g.fragment_shader = "gbuffer_ibl.frag";
    g.specialization = {0u, forward ? 1u : 0u, sh ? 1u : 0u};  // [0], the precision, make_pipeline sets
    set_alpha_mask(g, masked);
    pso = core_.make_pipeline(g);
  }
  return pso;
}

VkPipeline GeometryPass::lightmap_pipeline(bool masked, bool forward, bool double_sided) {
  const bool yuv = prebaked_.lightmap_format() == LightmapFormat::yuv_bc3;
  OwnedPipeline& pso = lightmap_pipelines_[masked][forward][yuv][double_sided];
  if (!pso) {
    GraphicsPipelineDesc g = pipeline_desc(false, double_sided);
    g.layout = prebaked_.pipeline_layout();
    g.vertex_shader = "gbuffer_lightmap.vert";
    g.fragment_shader = "gbuffer_lightmap.frag";
    g.specialization = {0u, forward ? 1u : 0u, yuv ? 1u : 0u};
    set_alpha_mask(g, masked);
    pso = core_.make_pipeline(g);
  }
  return pso;
}

void GeometryPass::add(PassContext& pc) {
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (ResourceId rt : core_.frame.gbuffer) b.use(rt, use::color_write);
        b.use(core_.frame.depth, use::depth_stencil_write);
        if (prebaked_.atlas()) b.use(prebaked_.atlas(), use::sampled);
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void GeometryPass::draw_parts(VkCommandBuffer cmd, const std::vector<DrawPart>& parts, uint32_t first_draw,
                              bool receivers) {
  const FrameState& f = core_.frame;
  const GpuScene& scene = *f.scene;
  FrameStats& stats = *f.stats;
  core_.bind_scene(cmd, scene, core_.geometry_pipeline_layout, core_.frame_set());
  DrawBindings bound;
  uint32_t bound_stencil = UINT32_MAX;
  bool prebaked_bound = false;
  for (uint32_t i = 0; i < parts.size(); ++i) {
    const DrawPart& part = parts[i];
    const GpuPrimitive& prim = scene.primitives()[part.primitive];  // validated
    const bool double_sided = (part.flags & kDrawDoubleSided) != 0;
    const bool skinned = part.skinned_vertex_offset >= 0;
    const VkPipeline forward = f.method->geometry_pipeline(skinned, double_sided);
    // The forward single-pass method's own pipelines keep the discard.
    const bool masked = forward || scene.material_alpha_masked(part.material);
    VkPipeline pso = forward ? forward : pipeline_[masked][skinned][double_sided].get();
    if (part.lightmap != kNoLightmap && prebaked_.lightmaps()) {  // validated: static, with per-vertex UVs
      pso = lightmap_pipeline(masked, forward != VK_NULL_HANDLE, double_sided);
      if (!prebaked_bound) prebaked_.bind(cmd), prebaked_bound = true;
    } else if (part.ibl != kNoIbl && prebaked_.active()) {
      pso = ibl_pipeline(masked, forward != VK_NULL_HANDLE, skinned, double_sided);
      if (!prebaked_bound) prebaked_.bind(cmd), prebaked_bound = true;
    }
    core_.bind_draw(cmd, bound, pso, core_.geometry_pipeline_layout, scene, part.material, part.world);
    const uint32_t stencil = receivers && !(part.flags & kDrawNoDecals) ? kDecalReceiverStencil : 0;
    if (stencil != bound_stencil) {
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, stencil);
      bound_stencil = stencil;
    }
    const int32_t base = core_.bind_part_vertices(cmd, scene, part, prim, true, bound.vertices);
    push_draw_index(cmd, core_.geometry_pipeline_layout, first_draw + i);  // (identical push range in both layouts)
    vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, first_draw + i);
    stats.draws += 1;
    stats.skinned_draws += skinned ? 1 : 0;
    stats.triangles += prim.index_count / 3;
  }
}

void GeometryPass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  const glm::vec4 bg = core_.reference ? encoding::encode_accumulation_reference(frame.background, glm::vec3(0.0f))
                                       : encoding::encode_accumulation(frame.background, glm::vec3(0.0f));  // no surface: no irradiance
  VkRenderingAttachmentInfo colors[kGBufferTargets] = {
      color_attachment(core_.gbuffer[0].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{bg.x, bg.y, bg.z, bg.w}}),
      color_attachment(core_.gbuffer[1].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}),
      color_attachment(core_.gbuffer[2].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.5f, 0.5f, 0.0f, 0.0f}}),
      color_attachment(core_.gbuffer[3].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}})};
  VkRenderingAttachmentInfo ds =
      depth_attachment(core_.depth.view(), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR,
                       VK_ATTACHMENT_STORE_OP_STORE, core_.far_depth);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {f.w, f.h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = kGBufferTargets;
  ri.pColorAttachments = colors;
  ri.pDepthAttachment = &ds;
  ri.pStencilAttachment = &ds;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  if (!frame.opaque.empty()) draw_parts(cmd, frame.opaque, 0, true);
  vkCmdEndRendering(cmd);
}

void WeaponPass::add(PassContext& pc) {
  const FrameDescription& frame = *core_.frame.desc;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (ResourceId rt : core_.frame.gbuffer) b.use(rt, use::color_blend);
        b.use(core_.frame.depth, use::depth_stencil_write);
        if (geometry_.prebaked().atlas()) b.use(geometry_.prebaked().atlas(), use::sampled);
        b.has_work(!frame.weapon.empty(), "no view-model");
      },
      [this, &frame](VkCommandBuffer cmd) {
        const FrameState& f = core_.frame;
        core_.begin_gbuffer_load(cmd, depth_attachment(core_.depth.view(), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                                                       VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_STORE));
        set_viewport(cmd, f.w, f.h, DepthRange::weapon, core_.reversed_z);
        geometry_.draw_parts(cmd, frame.weapon, static_cast<uint32_t>(frame.opaque.size()), false);
        f.stats->weapon_draws = static_cast<uint32_t>(frame.weapon.size());
        vkCmdEndRendering(cmd);
      });
}

}  // namespace halogen::render
