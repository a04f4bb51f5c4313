// See light_methods.h: the forward methods and their light lists.
#include <cstring>
#include <limits>

#include "halogen/render/culling.h"
#include "passes/light_methods.h"

namespace halogen::render {

ForwardLists::ForwardLists(Core& core) : core_(core) {
  // Bound in every frame (set 0, binding 3), used or not: valid from the start.
  core_.for_each_slot([&] {
    core_.grow_storage_buffer(per_frame_->buffer, per_frame_->capacity, 1024 * sizeof(uint32_t), true,
                              core_.frame_set(), HALOGEN_BINDING_FORWARD_LISTS);
  });
}

uint32_t ForwardLists::build() {
  const FrameDescription& frame = *core_.frame.desc;
  const GpuScene& scene = *core_.frame.scene;
  const std::size_t draws = frame.opaque.size() + frame.weapon.size();
  const std::size_t lights = frame.lights.size();
  lists_.assign(2 * draws, 0);
  per_light_.assign(lights + 1, 0);
  for (std::size_t d = 0; d < draws; ++d) {
    const DrawPart& part = d < frame.opaque.size() ? frame.opaque[d] : frame.weapon[d - frame.opaque.size()];
    const GpuPrimitive& prim = scene.primitives()[part.primitive];  // validated
    Bounds local = prim.bounds;
    if (part.skinned_vertex_offset >= 0) {  // this frame's pose, not the bind pose
      local = Bounds{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(-std::numeric_limits<float>::max())};
      for (uint32_t v = 0; v < prim.vertex_count; ++v) {
        const glm::vec3& p = frame.skinned_vertices[std::size_t(part.skinned_vertex_offset) + v].position;
        local.min = glm::min(local.min, p);
        local.max = glm::max(local.max, p);
      }
    }
    const Bounds world = transform_bounds(local, part.world);
    const glm::vec3 lo = world.min, hi = world.max;
    lists_[2 * d] = static_cast<uint32_t>(lists_.size());
    for (std::size_t l = 0; l < lights; ++l) {
      const LocalLight& light = frame.lights[l];
      if (!is_finite(light)) continue;  // not drawn (prepare_lights warns); a NaN would pair with every draw
      const glm::vec3 nearest = glm::clamp(light.position, lo, hi) - light.position;
      const float r = std::max(light.radius, 1e-4f);
      if (glm::dot(nearest, nearest) >= r * r) continue;
      lists_.push_back(static_cast<uint32_t>(l));
      per_light_[l + 1] += 1;
    }
    lists_[2 * d + 1] = static_cast<uint32_t>(lists_.size()) - lists_[2 * d];
  }
  // By light: a counting sort keeps each light's draws in draw order.
  for (std::size_t l = 0; l < lights; ++l) per_light_[l + 1] += per_light_[l];
  light_first_draw_ = per_light_;
  light_draw_list_.resize(per_light_[lights]);
  for (std::size_t d = 0; d < draws; ++d)
    for (uint32_t k = 0; k < lists_[2 * d + 1]; ++k)
      light_draw_list_[per_light_[lists_[lists_[2 * d] + k]]++] = static_cast<uint32_t>(d);
  core_.grow_storage_buffer(per_frame_->buffer, per_frame_->capacity, lists_.size() * sizeof(uint32_t), true,
                            core_.frame_set(), HALOGEN_BINDING_FORWARD_LISTS);
  std::memcpy(per_frame_->buffer.mapped(), lists_.data(), lists_.size() * sizeof(uint32_t));
  return static_cast<uint32_t>(light_draw_list_.size());
}

// The lights' LocalLightData in frame order (set 0, binding 2), and the lists.
static uint32_t prepare_forward(Core& core, ForwardLists& lists) {
  const FrameState& f = core.frame;
  core.ensure_local_light_capacity(f.lights.size());
  auto* out = static_cast<shader::LocalLightData*>(core.local_light_buffer().mapped());
  for (std::size_t i = 0; i < f.lights.size(); ++i) out[i] = f.lights[i].push;
  return f.light_count > 0 ? lists.build() : lists.clear();
}

ForwardSinglePass::ForwardSinglePass(Core& core, GeometryPass& geometry, ForwardLists& lists)
    : core_(core), geometry_(geometry), lists_(lists) {}

void ForwardSinglePass::ensure_pipelines() {
  if (pipelines_[0][0]) return;
  geometry_.make_variants(pipelines_, [](GraphicsPipelineDesc& g) {
    g.specialization = {0u, 1u};  // [1]: kForwardLights ([0], the precision, make_pipeline sets)
  });
}

void ForwardSinglePass::prepare() { core_.frame.stats->forward_light_pairs = prepare_forward(core_, lists_); }

VkPipeline ForwardSinglePass::geometry_pipeline(bool skinned, bool double_sided) const {
  return core_.frame.light_count > 0 ? pipelines_[skinned][double_sided].get() : VK_NULL_HANDLE;
}

ForwardMultiPass::ForwardMultiPass(Core& core, GeometryPass& geometry, ForwardLists& lists)
    : core_(core), geometry_(geometry), lists_(lists) {
  layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, core_.material_layout}, kDrawIndexPushBytes + sizeof(uint32_t));
}

void ForwardMultiPass::ensure_pipelines() {
  if (pipelines_[0][0]) return;
  geometry_.make_variants(pipelines_, [this](GraphicsPipelineDesc& g) {
    g.layout = layout_;
    g.fragment_shader = "forward_light.frag";
    g.color_formats = {core_.accumulation_format};
    g.blend = {additive_blend()};
    g.depth_write = false;
    g.depth_compare = VK_COMPARE_OP_EQUAL;  // the surface the geometry pass kept, no other
    g.stencil_test = false;
  });
}

void ForwardMultiPass::prepare() { core_.frame.stats->forward_light_pairs = prepare_forward(core_, lists_); }

void ForwardMultiPass::Pass::add(PassContext& pc) {
  const FrameState& f = m_.core_.frame;
  const bool active = f.method == &m_;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(f.gbuffer[0], use::color_blend);
        b.use(f.depth, use::depth_read_stencil_write);
        b.has_work(active && f.light_count > 0 && !m_.lists_.draws().empty(),
                   !active || f.light_count == 0 ? idle_lights_reason(f, active) : "no light reaches an object");
      },
      [this](VkCommandBuffer cmd) { m_.record(cmd); });
}

void ForwardMultiPass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  const GpuScene& scene = *f.scene;
  const VkRenderingAttachmentInfo depth_read = core_.depth_read();
  core_.begin_rt0_pass(cmd, &depth_read);
  core_.bind_scene(cmd, scene, layout_, core_.frame_set());
  const auto world_draws = static_cast<uint32_t>(frame.opaque.size());
  DrawBindings bound;
  int bound_range = -1;  // 0 world, 1 weapon
  for (uint32_t l = 0; l < f.light_count; ++l) {
    if (lists_.first(l) == lists_.first(l + 1)) continue;  // it reaches no object
    vkCmdPushConstants(cmd, layout_, kVertexFragment, kDrawIndexPushBytes, sizeof l, &l);  // after the draw index
    for (uint32_t k = lists_.first(l); k < lists_.first(l + 1); ++k) {
      const uint32_t d = lists_.draws()[k];
      const DrawPart& part = d < world_draws ? frame.opaque[d] : frame.weapon[d - world_draws];
      const GpuPrimitive& prim = scene.primitives()[part.primitive];
      const int range = d < world_draws ? 0 : 1;
      if (range != bound_range) {
        set_viewport(cmd, f.w, f.h, range ? DepthRange::weapon : DepthRange::world, core_.reversed_z);
        bound_range = range;
      }
      const bool skinned = part.skinned_vertex_offset >= 0;
      core_.bind_draw(cmd, bound, pipelines_[skinned][(part.flags & kDrawDoubleSided) != 0], layout_, scene,
                      part.material, part.world);
      const int32_t base = core_.bind_part_vertices(cmd, scene, part, prim, true, bound.vertices);
      push_draw_index(cmd, layout_, d);
      vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, d);
    }
  }
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
