// See light_methods.h: the tiled compute method.
#include "passes/light_methods.h"

namespace halogen::render {
namespace {

constexpr uint32_t kTileSize = 16;  // tiled_common.glsl's

// The tiled method's push constants (tiled_common.glsl), for a w x h frame and its lights;
// first_word: the shading dispatch's window of lights starts at light 32 * first_word.
// Multisampled: the MsaaLighting scheme and the edge thresholds (msaa_edge.glsl).
struct TiledPush {
  uint32_t light_count, tiles_x, tiles_y, mask_words, first_word;
  uint32_t scheme = 0;
  float edge_depth = 0.0f, edge_normal = 0.0f, edge_material = 0.0f;
};
TiledPush tiled_push(uint32_t w, uint32_t h, uint32_t light_count, const RendererSettings& s) {
  return {light_count,
          (w + kTileSize - 1) / kTileSize,
          (h + kTileSize - 1) / kTileSize,
          (light_count + 31) / 32,
          0,
          static_cast<uint32_t>(s.msaa_lighting),
          s.msaa_edge_depth,
          s.msaa_edge_normal,
          s.msaa_edge_material};
}

}  // namespace

TiledLights::TiledLights(Core& core) : core_(core) {
  constexpr VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  constexpr VkDescriptorType tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_GBUFFER_NORMAL, tex, 1, cs, nullptr},
                                        {HALOGEN_BINDING_GBUFFER_MOTION_SPEC, tex, 1, cs, nullptr},
                                        {HALOGEN_BINDING_GBUFFER_ALBEDO, tex, 1, cs, nullptr},
                                        {HALOGEN_BINDING_GBUFFER_DEPTH, tex, 1, cs, nullptr},
                                        {HALOGEN_BINDING_TILED_ACCUMULATION, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                                        {HALOGEN_BINDING_TILE_MASKS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr},
                                        {HALOGEN_BINDING_TILED_LIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1, cs, nullptr},
                                        {HALOGEN_BINDING_TILED_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr}});
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, layout_}, sizeof(TiledPush), cs);
  core_.for_each_slot([&] {
    PerFrameData& pf = *per_frame_;
    pf.set = core_.allocate_set(layout_);
    core_.grow_storage_buffer(pf.tile_masks, pf.tile_mask_capacity, 4096, false, pf.set, HALOGEN_BINDING_TILE_MASKS);
    pf.evaluations = Buffer(core_.ctx, sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    core_.write_buffer_descriptor(pf.set, HALOGEN_BINDING_TILED_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pf.evaluations,
                                  sizeof(uint32_t));
  });
}

void TiledLights::ensure_pipelines() {
  if (shade_) return;
  const uint32_t precision = core_.reference ? 1u : 0u;
  const std::string ms = core_.multisampled() ? "_ms" : "";
  cull_ = create_compute_pipeline(core_.ctx, core_.cache.handle(), pipeline_layout_, "tiled_cull" + ms + ".comp", {precision});
  shade_ = create_compute_pipeline(core_.ctx, core_.cache.handle(), pipeline_layout_,
                                   (core_.reference ? "tiled_lights_reference" : "tiled_lights") + ms + ".comp", {precision});
}

void TiledLights::write_target_descriptors() {
  if (core_.multisampled() && !core_.tiled_msaa()) return;  // not built: the frame refuses the method
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  const VkDescriptorSet set_ = per_frame_->set;
  for (uint32_t i = 1; i < kGBufferTargets; ++i)
    core_.write_image_descriptor(set_, HALOGEN_BINDING_GBUFFER_NORMAL + i - 1, t, core_.point_sampler, core_.gbuffer[i].view(),
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  core_.write_image_descriptor(set_, HALOGEN_BINDING_GBUFFER_DEPTH, t, core_.point_sampler, core_.depth.depth_view(),
                               kLightingDepthLayout);
  core_.write_image_descriptor(set_, HALOGEN_BINDING_TILED_ACCUMULATION, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_NULL_HANDLE,
                               core_.gbuffer[0].storage_view(), VK_IMAGE_LAYOUT_GENERAL);
}

// The LocalLightData (LightList made them) of the lights this pass shades (FrameState::
// tiled_lights: every light, or the adaptive method's share), in frame order, and room for the
// masks.
void TiledLights::prepare() {
  const FrameState& f = core_.frame;
  core_.ensure_local_light_capacity(f.tiled_lights.size());
  auto* out = static_cast<shader::LocalLightData*>(core_.local_light_buffer().mapped());
  for (std::size_t k = 0; k < f.tiled_lights.size(); ++k) out[k] = f.lights[f.tiled_lights[k]].push;
  PerFrameData& pf = *per_frame_;
  if (pf.light_window_of != core_.local_light_buffer().handle()) {  // grown: a new buffer
    pf.light_window_of = core_.local_light_buffer().handle();
    core_.write_buffer_descriptor(pf.set, HALOGEN_BINDING_TILED_LIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC,
                                  core_.local_light_buffer(), kLightWindowBytes);
  }
  const TiledPush grid = tiled_push(f.w, f.h, static_cast<uint32_t>(f.tiled_lights.size()), *f.settings);
  core_.grow_storage_buffer(pf.tile_masks, pf.tile_mask_capacity,
                            VkDeviceSize(grid.tiles_x) * grid.tiles_y * grid.mask_words * sizeof(uint32_t), false, pf.set,
                            HALOGEN_BINDING_TILE_MASKS);
}

void TiledLights::Pass::add(PassContext& pc) {
  const FrameState& f = m_.core_.frame;
  const bool active = f.method == &m_ || f.method->kind() == LightingMethod::adaptive;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(f.gbuffer[0], use::storage_compute);
        for (uint32_t i = 1; i < kGBufferTargets; ++i) b.use(f.gbuffer[i], use::sampled);
        b.use(f.depth, use::depth_sampled);
        b.has_work(active && !f.tiled_lights.empty(),
                   active && f.light_count > 0 ? "no light tiled" : idle_lights_reason(f, active));
      },
      [this](VkCommandBuffer cmd) { m_.record(cmd); });
}

void TiledLights::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  TiledPush push = tiled_push(f.w, f.h, static_cast<uint32_t>(f.tiled_lights.size()), *f.settings);
  VkDescriptorSet sets[] = {core_.frame_set(), per_frame_->set};
  const auto bind = [&](uint32_t window) {
    const uint32_t offset = static_cast<uint32_t>(window * kLightWindowBytes);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 2, sets, 1, &offset);
  };
  const uint32_t tiles = push.tiles_x * push.tiles_y;
  vkCmdFillBuffer(cmd, per_frame_->evaluations.handle(), 0, sizeof(uint32_t), 0);
  memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  // Per window of kLightWindow lights (one window up to 128): the cull writes the window's mask
  // words, the shading adds the window's sum into RT0. Each window's shading waits for its masks
  // and for the previous window's RT0 writes.
  const auto windows = static_cast<uint32_t>((f.tiled_lights.size() + kLightWindow - 1) / kLightWindow);
  for (uint32_t window = 0; window < windows; ++window) {
    bind(window);
    push.first_word = window * static_cast<uint32_t>(kLightWindow / 32);
    vkCmdPushConstants(cmd, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_);
    vkCmdDispatch(cmd, (tiles + 63) / 64, 1, 1);
    memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, shade_);
    vkCmdDispatch(cmd, (f.w + 7) / 8, (f.h + 7) / 8, 1);
  }
  memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  f.stats->tiles = tiles;
  per_frame_->ran = true;
}

void TiledLights::read_results(FrameStats& stats) {
  PerFrameData& pf = *per_frame_;
  if (!pf.ran) return;
  pf.ran = false;
  stats.tiled_pixel_lights = *static_cast<const uint32_t*>(pf.evaluations.mapped());
}

}  // namespace halogen::render
