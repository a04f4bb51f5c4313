// See transparent_pass.h.
#include "passes/transparent_pass.h"

#include <array>
#include <cstddef>
#include <cstring>

namespace halogen::render {
namespace {

// Premultiplied alpha into RT0's colour:  rgb' = src + rgb * (1 - src.a); RT0's alpha (the
// intensity the decals read) is kept.
VkPipelineColorBlendAttachmentState premultiplied_blend() {
  VkPipelineColorBlendAttachmentState b{};
  b.blendEnable = VK_TRUE;
  b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
  b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  b.colorBlendOp = VK_BLEND_OP_ADD;
  b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
  b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  b.alphaBlendOp = VK_BLEND_OP_ADD;
  b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  return b;
}

// The push constants: the draw index every gbuffer*.vert reads at offset 0, then the part's
// TransparentData at 16 (transparent_main.glsl).
struct TransparentPush {
  uint32_t draw = 0;
  uint32_t pad[3] = {};
  shader::TransparentData part{};
};
static_assert(offsetof(TransparentPush, part) == 16 && sizeof(TransparentPush) <= 128);

}  // namespace

TransparentPass::TransparentPass(Core& core, GeometryPass& geometry) : core_(core), geometry_(geometry) {
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_TRANSPARENT_LIGHTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                                         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  pipeline_layout_ = make_pipeline_layout(
      core_.ctx, {core_.frame_layout, core_.material_layout, layout_, core_.gbuffer_layout}, sizeof(TransparentPush));
  static_assert(HALOGEN_SET_TRANSPARENT == 2 && HALOGEN_SET_TRANSPARENT_PREBAKED == 4);
  ibl_pipeline_layout_ = make_pipeline_layout(
      core_.ctx,
      {core_.frame_layout, core_.material_layout, layout_, core_.gbuffer_layout, geometry_.prebaked().set_layout()},
      sizeof(TransparentPush));
  core_.for_each_slot([&] {
    PerFrameData& pf = *per_frame_;
    pf.set = core_.allocate_set(layout_);
    core_.grow_storage_buffer(pf.lights, pf.capacity, 16 * sizeof(shader::LocalLightData), true, pf.set,
                              HALOGEN_BINDING_TRANSPARENT_LIGHTS);
  });
}

bool TransparentPass::sun_shadowed() const {
  const FrameState& f = core_.frame;
  return f.settings->transparent_sun_shadow && f.desc->sun_shadow.count > 0 && f.desc->sun_shadow.sun == 0;
}

bool TransparentPass::ibl() const { return geometry_.prebaked().active(); }

void TransparentPass::write_lights() {
  const FrameState& f = core_.frame;
  if (f.desc->transparent.empty() || f.lights.empty()) return;
  PerFrameData& pf = *per_frame_;
  core_.grow_storage_buffer(pf.lights, pf.capacity, f.lights.size() * sizeof(shader::LocalLightData), true, pf.set,
                            HALOGEN_BINDING_TRANSPARENT_LIGHTS);
  auto* out = static_cast<shader::LocalLightData*>(pf.lights.mapped());
  for (std::size_t i = 0; i < f.lights.size(); ++i) out[i] = f.lights[i].push;
}

void TransparentPass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(f.gbuffer[0], use::color_blend);
        b.use(f.depth, use::depth_read_stencil_write);
        if (sun_shadowed()) b.use(f.cascade_map, use::sampled);
        if (ibl() && geometry_.prebaked().atlas()) b.use(geometry_.prebaked().atlas(), use::sampled);
        b.has_work(!f.desc->transparent.empty(), "no transparent parts");
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void TransparentPass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  const GpuScene& scene = *f.scene;
  const bool shadowed = sun_shadowed();
  const PrebakedLight& prebaked = geometry_.prebaked();
  const bool ibl = this->ibl();
  // The pre-baked light's kind for a part: 0 the ambient term, 1 its IBL map, 2 its coefficients.
  const int ibl_kind = ibl ? (prebaked.sh() ? 2 : 1) : 0;
  auto pipelines_for = [&](int kind) -> OwnedPipeline(&)[2][2] {
    auto& pipelines = pipelines_[kind][shadowed];
    if (!pipelines[0][0])
      geometry_.make_variants(pipelines, [this, shadowed, kind](GraphicsPipelineDesc& g) {
        g.layout = kind ? ibl_pipeline_layout_ : pipeline_layout_;
        g.fragment_shader = kind ? "transparent_ibl.frag" : "transparent.frag";
        g.color_formats = {core_.accumulation_format};
        g.blend = {premultiplied_blend()};
        g.depth_write = false;
        g.stencil_test = false;
        g.specialization = {0u, shadowed ? 1u : 0u};
        if (kind) g.specialization.push_back(kind == 2 ? 1u : 0u);
      });
    return pipelines;
  };

  TransparentPush push{};
  if (!frame.suns.empty()) {  // the first sun, unshadowed
    const DirectionalLight& sun = frame.suns.front();
    push.part.sun_direction = glm::vec4(-glm::normalize(glm::mat3(frame.view.view) * sun.direction), 1.0f);
    push.part.sun_color = glm::vec4(sun.color * sun.intensity, shadowed ? 1.0f : 0.0f);
  }
  const VkRenderingAttachmentInfo depth_read = core_.depth_read();
  core_.begin_rt0_pass(cmd, &depth_read);
  set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  // Both layouts share sets 0 to 3 (compatible for them), so the sets bound through the first
  // stay bound under the second; set 4 is bound once, before the first IBL draw.
  core_.bind_scene(cmd, scene, pipeline_layout_, core_.frame_set());
  const std::array<VkDescriptorSet, 2> sets = {per_frame_->set, core_.resolved_set()};  // sets 2 and 3 (the cascades)
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, HALOGEN_SET_TRANSPARENT, 2, sets.data(),
                          0, nullptr);
  const auto first_draw = static_cast<uint32_t>(frame.opaque.size() + frame.weapon.size());
  const auto lights = static_cast<uint32_t>(f.lights.size());
  DrawBindings bound;
  bool prebaked_bound = false;
  for (uint32_t i = 0; i < frame.transparent.size(); ++i) {
    const TransparentPart& t = frame.transparent[i];
    const DrawPart& part = t.part;
    const GpuPrimitive& prim = scene.primitives()[part.primitive];  // validated
    const bool skinned = part.skinned_vertex_offset >= 0;
    const int kind = part.ibl != kNoIbl ? ibl_kind : 0;  // validated: a map of the frame's
    const VkPipelineLayout layout = kind ? ibl_pipeline_layout_ : pipeline_layout_;
    if (kind && !prebaked_bound) prebaked.bind(cmd, ibl_pipeline_layout_, HALOGEN_SET_TRANSPARENT_PREBAKED), prebaked_bound = true;
    core_.bind_draw(cmd, bound, pipelines_for(kind)[skinned][(part.flags & kDrawDoubleSided) != 0], layout, scene,
                    part.material, part.world);
    for (uint32_t k = 0; k < kTransparentLights; ++k)  // a light the renderer has no data for is none
      push.part.lights[k] = t.lights[k] < lights ? t.lights[k] : HALOGEN_NO_LIGHT;
    push.draw = first_draw + i;
    vkCmdPushConstants(cmd, layout, kVertexFragment, 0, sizeof push, &push);
    const int32_t base = core_.bind_part_vertices(cmd, scene, part, prim, true, bound.vertices);
    vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, first_draw + i);
    f.stats->transparent_draws += 1;
    f.stats->triangles += prim.index_count / 3;
  }
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
