// See shadow_maps.h.
#include "passes/shadow_maps.h"

#include <algorithm>

#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

constexpr VkImageUsageFlags kCopyUsage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;

}  // namespace

ShadowMaps::ShadowMaps(Core& core) : core_(core) {
  GraphicsPipelineDesc shadow;
  shadow.layout = core_.geometry_pipeline_layout;  // set 0 = frame layout (view UBO + per-draw SSBO)
  shadow.vertex_shader = "shadow.vert";
  shadow.vertex_bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  shadow.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)}};
  shadow.depth_format = kShadowFormat;
  shadow.cull = VK_CULL_MODE_NONE;  // both faces: no light leaks through open or thin geometry
  shadow.depth_test = true;
  shadow.depth_write = true;
  shadow.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  shadow.depth_clamp = true;  // casters behind the light's near plane still cast
  shadow.depth_bias = true;
  pipeline_ = core_.make_pipeline(shadow);
  map_ = make_map(size_, kCopyUsage);
  for (KeptMap& k : kept_) k.image = make_map(size_, kCopyUsage);  // all up front: a steady count of objects
  core_.for_each_slot([&] {
    per_frame_->frame_set = core_.allocate_set(core_.frame_layout);
    write_map_descriptor();
    ensure_capacity(64, 4);
  });
}

void ShadowMaps::write_map_descriptor() const {
  core_.for_each_lighting_set([&](VkDescriptorSet set) {
    core_.write_image_descriptor(set, HALOGEN_BINDING_SHADOW_MAP, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                 core_.shadow_sampler, map_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
}

Image ShadowMaps::make_map(uint32_t size, VkImageUsageFlags extra_usage) const {
  ImageDesc sd;
  sd.width = sd.height = size;
  sd.format = kShadowFormat;
  sd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | extra_usage;
  Image map(core_.ctx, sd);
  core_.ctx.submit_and_wait([&](VkCommandBuffer c) {
    image_barrier(c, map.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  return map;
}

void ShadowMaps::ensure_size(const RendererSettings& settings) {
  uint32_t size = shadow_map_size_of(settings.shadow_map_size);
  if (core_.reference) size = std::max(size, kReferenceShadowMapSize);
  if (size == size_) return;
  HALOGEN_VK(vkDeviceWaitIdle(core_.ctx.device()));  // every slot's set names the old map
  map_ = make_map(size, kCopyUsage);
  size_ = size;
  for (KeptMap& k : kept_) k = KeptMap{make_map(size, kCopyUsage)};  // at the new size, empty
  core_.for_each_slot([&] { write_map_descriptor(); });
}

void ShadowMaps::ensure_capacity(std::size_t draws, std::size_t lists) {
  PerFrameData& pf = *per_frame_;
  if (draws > pf.draw_capacity) {
    pf.draw_capacity = std::max(draws, pf.draw_capacity * 2);
    pf.draw_buffer = Buffer(core_.ctx, pf.draw_capacity * sizeof(glm::mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    core_.write_frame_set(pf.frame_set, pf.draw_buffer);
  }
  if (lists > pf.data_capacity) {
    pf.data_capacity = std::max(lists, pf.data_capacity * 2);
    pf.data_buffer =
        Buffer(core_.ctx, pf.data_capacity * sizeof(shader::ShadowData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    core_.for_each_lighting_set([&](VkDescriptorSet set) {
      core_.write_buffer_descriptor(set, HALOGEN_BINDING_SHADOW_DATA, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pf.data_buffer,
                                    VK_WHOLE_SIZE);
    });
  }
}

void ShadowMaps::write(const FrameDescription& frame, const RendererSettings& settings) {
  std::size_t draws = 0;
  list_first_draw_.clear();
  for (const ShadowList& list : frame.shadow_lists) {
    list_first_draw_.push_back(static_cast<uint32_t>(draws));
    draws += list.parts.size() * std::clamp<uint32_t>(list.faces, 1, 6);
  }
  const SunShadow& sun = frame.sun_shadow;
  for (uint32_t c = 0; c < sun.count; ++c) {
    cascade_first_draw_[c] = static_cast<uint32_t>(draws);
    draws += sun.parts[c].size();
  }
  ensure_capacity(std::max<std::size_t>(draws, 1), std::max<std::size_t>(frame.shadow_lists.size(), 1));
  // Per list: face-major entries (face f, part p at first + f * parts + p).
  auto* mvp = static_cast<glm::mat4*>(per_frame_->draw_buffer.mapped());
  auto* data = static_cast<shader::ShadowData*>(per_frame_->data_buffer.mapped());
  const glm::mat4 inv_view = glm::inverse(frame.view.view);
  for (std::size_t l = 0; l < frame.shadow_lists.size(); ++l) {
    const ShadowList& list = frame.shadow_lists[l];
    const uint32_t faces = std::clamp<uint32_t>(list.faces, 1, 6);
    for (uint32_t f = 0; f < faces; ++f) {
      for (std::size_t p = 0; p < list.parts.size(); ++p)
        mvp[list_first_draw_[l] + f * list.parts.size() + p] = list.view_proj[f] * list.parts[p].world;
      data[l].view_to_light_clip[f] = list.view_proj[f] * inv_view;
    }
    data[l].params = glm::vec4(0.0f, 1.0f / float(size_), 0.0f, float(faces));
  }
  // Per light: fade strength and the normal offset (a texel's footprint grows with distance:
  // 2 tan(fov / 2) / size per unit distance).
  const std::vector<LightDraw>& lights = core_.frame.lights;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const LightDraw& ld = lights[i];
    if (ld.shadow < 0) continue;
    const bool cube = frame.shadow_lists[ld.shadow].faces == 6;
    const float fov = cube ? point_shadow_fov() : spot_shadow_fov(frame.lights[i]);
    const float texels = cube ? float(size_ / 3) : float(size_);
    data[ld.shadow].params.x = ld.shadow_strength;
    data[ld.shadow].params.z = settings.shadow_normal_offset_texels * 2.0f * std::tan(0.5f * fov) / texels;
  }
  // The sun's cascades: object -> cascade clip per draw.
  for (uint32_t c = 0; c < sun.count; ++c)
    for (std::size_t p = 0; p < sun.parts[c].size(); ++p)
      mvp[cascade_first_draw_[c] + p] = sun.view_proj[c] * sun.parts[c][p].world;
}

void ShadowMaps::begin_pass(VkCommandBuffer cmd, const Image& map) const {
  VkRenderingAttachmentInfo depth_att = depth_attachment(map.view(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                                         VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {map.desc().width, map.desc().height}};
  info.layerCount = 1;
  info.pDepthAttachment = &depth_att;
  vkCmdBeginRendering(cmd, &info);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  const RendererSettings& settings = *core_.frame.settings;
  vkCmdSetDepthBias(cmd, settings.shadow_bias_constant, 0.0f, settings.shadow_bias_slope);
  core_.bind_scene(cmd, *core_.frame.scene, core_.geometry_pipeline_layout, per_frame_->frame_set);
}

void ShadowMaps::draw(VkCommandBuffer cmd, const std::vector<DrawPart>& parts, uint32_t first_draw, int& bound) const {
  const GpuScene& scene = *core_.frame.scene;
  for (uint32_t p = 0; p < parts.size(); ++p) {
    const GpuPrimitive& prim = scene.primitives()[parts[p].primitive];  // validated
    const int32_t base = core_.bind_part_vertices(cmd, scene, parts[p], prim, false, bound);
    push_draw_index(cmd, core_.geometry_pipeline_layout, first_draw + p);
    vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, first_draw + p);
  }
}

ShadowMaps::MapKey ShadowMaps::list_key(int32_t list) const {
  const FrameState& f = core_.frame;
  return {f.desc->shadow_lists[list].cache_key, f.scene->id(), f.settings->shadow_bias_constant,
          f.settings->shadow_bias_slope};
}

void ShadowMaps::copy_map(VkCommandBuffer cmd, const Image& from, const Image& to) {
  // Both rest in SHADER_READ_ONLY: sampled by the lighting (map_), or copied (a kept map).
  constexpr VkPipelineStageFlags2 kUsers = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
  constexpr VkAccessFlags2 kReads = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT;
  image_barrier(cmd, from.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kUsers, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT);
  image_barrier(cmd, to.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kUsers, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkImageCopy region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  region.dstSubresource = region.srcSubresource;
  region.extent = {size_, size_, 1};
  vkCmdCopyImage(cmd, from.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                 &region);
  image_barrier(cmd, from.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_NONE, kUsers,
                kReads);
  image_barrier(cmd, to.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, kUsers, kReads);
}

void ShadowMaps::render_list(VkCommandBuffer cmd, int32_t list, const VkConditionalRenderingBeginInfoEXT* predicate) {
  const MapKey key = list_key(list);
  if (!core_.frame.settings->shadow_cache || key.list == 0) {
    render_into_map(cmd, list, predicate);
    return;
  }
  ++clock_;
  for (KeptMap& kept : kept_)
    if (kept.key == key) {
      copy_map(cmd, kept.image, map_);
      kept.used = clock_;
      core_.frame.stats->shadow_maps_reused += 1;
      return;
    }
  // Not kept: rendered whatever the predicate would say (a kept map must hold its list), then
  // kept in place of the least recently used.
  render_into_map(cmd, list, nullptr);
  KeptMap& slot = *std::min_element(kept_.begin(), kept_.end(), [](const KeptMap& a, const KeptMap& b) { return a.used < b.used; });
  copy_map(cmd, map_, slot.image);
  slot.key = key;
  slot.used = clock_;
}

void ShadowMaps::render_into_map(VkCommandBuffer cmd, int32_t list, const VkConditionalRenderingBeginInfoEXT* predicate) {
  image_barrier(cmd, map_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
  begin_pass(cmd, map_);
  if (predicate) core_.ctx.cmd_begin_conditional_rendering(cmd, predicate);  // after the binds, which it would not skip anyway
  const ShadowList& sl = core_.frame.desc->shadow_lists[list];
  const uint32_t faces = std::clamp<uint32_t>(sl.faces, 1, 6);
  int bound = 0;  // begin_pass bound the scene's vertices
  for (uint32_t f = 0; f < faces; ++f) {
    // A spot fills the map; cube face f owns tile (f % 3, f / 3) of the 3x2 grid.
    const uint32_t size = faces == 1 ? size_ : size_ / 3;
    VkViewport vp{float((f % 3) * size), float((f / 3) * size), float(size), float(size), 0.0f, 1.0f};
    VkRect2D scissor{{int32_t((f % 3) * size), int32_t((f / 3) * size)}, {size, size}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    draw(cmd, sl.parts, list_first_draw_[list] + f * static_cast<uint32_t>(sl.parts.size()), bound);
  }
  core_.frame.stats->shadow_draws += static_cast<uint32_t>(sl.parts.size()) * faces;
  if (predicate) core_.ctx.cmd_end_conditional_rendering(cmd);
  end_pass(cmd);
  image_barrier(cmd, map_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace halogen::render
