// See decal_pass.h.
#include "passes/decal_pass.h"

#include <cstring>
#include <tuple>

#include "halogen/render/error.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {
// The 2D array textures of a DecalSet: albedo (sRGB) and normal maps, one layer per kind.
constexpr VkFormat kDecalAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kDecalNormalFormat = VK_FORMAT_R8G8B8A8_UNORM;
}  // namespace

DecalPass::DecalPass(Core& core) : core_(core) {
  constexpr VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
  constexpr VkDescriptorType tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_DECAL_DEPTH, tex, 1, fs, nullptr},
                                        {HALOGEN_BINDING_DECAL_ALBEDO, tex, 1, fs, nullptr},
                                        {HALOGEN_BINDING_DECAL_NORMAL, tex, 1, fs, nullptr},
                                        {HALOGEN_BINDING_DECALS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, kVertexFragment, nullptr}});
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, layout_}, 0);
  GraphicsPipelineDesc dp;
  dp.layout = pipeline_layout_;
  dp.vertex_shader = "decal.vert";
  dp.fragment_shader = core_.gbuffer_reader("decal.frag");
  dp.samples = core_.sample_bits;
  dp.vertex_bindings = {{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
  dp.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  dp.color_formats = {core_.accumulation_format, core_.normal_format, kMotionSpecFormat, kAlbedoFormat};
  constexpr VkColorComponentFlags rgb = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT;
  auto lerp_blend = [](VkColorComponentFlags mask) {
    VkPipelineColorBlendAttachmentState b{};
    b.blendEnable = VK_TRUE;
    b.srcColorBlendFactor = b.srcAlphaBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    b.dstColorBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
    b.colorWriteMask = mask;
    return b;
  };
  VkPipelineColorBlendAttachmentState fix_light = lerp_blend(rgb);  // the intensity channel as the factor
  fix_light.srcColorBlendFactor = VK_BLEND_FACTOR_DST_ALPHA;
  VkPipelineColorBlendAttachmentState spec = lerp_blend(VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT);
  spec.srcAlphaBlendFactor = VK_BLEND_FACTOR_CONSTANT_ALPHA;  // the kind's spec intensity, per draw
  dp.blend = {fix_light, lerp_blend(VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT), spec, lerp_blend(rgb)};
  dp.blend_constants = true;
  dp.depth_format = core_.depth_format;
  dp.stencil_format = core_.depth_format;
  dp.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  dp.cull = VK_CULL_MODE_FRONT_BIT;
  dp.depth_clamp = true;
  dp.depth_test = true;
  dp.depth_compare = VK_COMPARE_OP_GREATER_OR_EQUAL;
  dp.stencil_test = true;
  dp.stencil_front = dp.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP,
                                        VK_COMPARE_OP_EQUAL, 0xFF, 0x00, kDecalReceiverStencil};
  pipeline_ = core_.make_pipeline(dp);

  std::vector<glm::vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  // Per face (axis, side): its four corners around the face, wound counter-clockwise seen
  // from outside (the light volumes' convention).
  std::vector<uint16_t> indices;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = 1 << ((axis + 1) % 3), v = 1 << ((axis + 2) % 3), base = side ? 1 << axis : 0;
      uint16_t quad[4] = {uint16_t(base), uint16_t(base | u), uint16_t(base | u | v), uint16_t(base | v)};
      glm::vec3 normal(0.0f);
      normal[axis] = side ? 1.0f : -1.0f;
      if (glm::dot(glm::cross(corners[quad[1]] - corners[quad[0]], corners[quad[2]] - corners[quad[0]]), normal) < 0.0f)
        std::swap(quad[1], quad[3]);
      for (int k : {0, 1, 2, 0, 2, 3}) indices.push_back(quad[k]);
    }
  cube_vertices_ = upload_buffer(core_.ctx, std::as_bytes(std::span(corners)), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  cube_indices_ = upload_buffer(core_.ctx, std::as_bytes(std::span(indices)), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  core_.for_each_slot([&] {
    PerFrameData& pf = *per_frame_;
    pf.set = core_.allocate_set(layout_);
    pf.capacity = 64;
    pf.buffer = Buffer(core_.ctx, pf.capacity * sizeof(shader::DecalData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    core_.write_buffer_descriptor(pf.set, HALOGEN_BINDING_DECALS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pf.buffer,
                                  VK_WHOLE_SIZE);
  });
  DecalSet placeholder;
  placeholder.size = 1;
  placeholder.kinds.resize(1);
  placeholder.kinds[0].albedo = {1, 1, 4, PixelType::u8, std::vector<std::byte>(4, std::byte{0})};
  upload(placeholder);
  kinds_.clear();  // no kind may be drawn until a real set arrives
}

void DecalPass::upload(const DecalSet& set) {
  const auto layers = static_cast<uint32_t>(set.kinds.size());
  const std::size_t layer_bytes = std::size_t(set.size) * set.size * 4;
  std::vector<std::byte> albedo(layer_bytes * layers), normal(layer_bytes * layers);
  std::vector<KindParams> params;
  for (uint32_t k = 0; k < layers; ++k) {
    const DecalKind& kind = set.kinds[k];
    auto fits = [&](const HostImage& image) {
      return image.width == set.size && image.height == set.size && image.channels == 4 &&
             image.type == PixelType::u8 && image.pixels.size() == layer_bytes;
    };
    if (!fits(kind.albedo) || (!kind.normal.empty() && !fits(kind.normal)))
      throw Error("decal set: kind '" + kind.name + "' needs RGBA8 images of " + std::to_string(set.size) + "x" +
                  std::to_string(set.size));
    std::memcpy(albedo.data() + k * layer_bytes, kind.albedo.pixels.data(), layer_bytes);
    if (!kind.normal.empty()) {
      std::memcpy(normal.data() + k * layer_bytes, kind.normal.pixels.data(), layer_bytes);
    } else {  // flat: the decal keeps the surface's normal anyway (strength 0)
      for (std::size_t i = 0; i < layer_bytes; i += 4) {
        normal[k * layer_bytes + i + 0] = normal[k * layer_bytes + i + 1] = std::byte{128};
        normal[k * layer_bytes + i + 2] = normal[k * layer_bytes + i + 3] = std::byte{255};
      }
    }
    KindParams p;
    p.fade = glm::vec4(std::cos(glm::radians(kind.fade_start_degrees)), std::cos(glm::radians(kind.fade_end_degrees)),
                       kind.normal.empty() ? 0.0f : kind.normal_strength, 0.0f);
    p.specular = glm::vec4(encoding::encode_spec_power(kind.spec_power), kind.spec_intensity,
                           kind.writes_specular ? 1.0f : 0.0f, 0.0f);
    params.push_back(p);
  }
  // The old textures may still be named by a frame in flight.
  HALOGEN_VK(vkDeviceWaitIdle(core_.ctx.device()));
  for (auto [image, format, texels] : {std::tuple{&albedo_, kDecalAlbedoFormat, &albedo},
                                       std::tuple{&normal_, kDecalNormalFormat, &normal}}) {
    ImageDesc d;
    d.width = d.height = set.size;
    d.layers = layers;
    d.array_view = true;
    d.mip_levels = mip_count(set.size, set.size);
    d.format = format;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    *image = Image(core_.ctx, d);
    upload_image(core_.ctx, *image, *texels);
  }
  VkDescriptorImageInfo infos[2] = {{core_.decal_sampler, albedo_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                    {core_.decal_sampler, normal_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet w[2]{};
  for (uint32_t i = 0; i < 2; ++i) {
    w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    w[i].dstSet = VK_NULL_HANDLE;  // each slot's, below
    static_assert(HALOGEN_BINDING_DECAL_NORMAL == HALOGEN_BINDING_DECAL_ALBEDO + 1);
    w[i].dstBinding = HALOGEN_BINDING_DECAL_ALBEDO + i;  // then HALOGEN_BINDING_DECAL_NORMAL
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[i].pImageInfo = &infos[i];
  }
  core_.for_each_slot([&] {
    w[0].dstSet = w[1].dstSet = per_frame_->set;
    vkUpdateDescriptorSets(core_.ctx.device(), 2, w, 0, nullptr);
  });
  kinds_ = std::move(params);
}

void DecalPass::write_decals(const FrameDescription& frame) {
  PerFrameData& pf = *per_frame_;
  if (frame.decals.size() > pf.capacity) {
    pf.capacity = std::max(frame.decals.size(), pf.capacity * 2);
    pf.buffer = Buffer(core_.ctx, pf.capacity * sizeof(shader::DecalData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    core_.write_buffer_descriptor(pf.set, HALOGEN_BINDING_DECALS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pf.buffer,
                                  VK_WHOLE_SIZE);
  }
  auto* decals = static_cast<shader::DecalData*>(pf.buffer.mapped());
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  for (std::size_t i = 0; i < frame.decals.size(); ++i) {
    const Decal& decal = frame.decals[i];
    const KindParams& kind = kinds_[decal.material];  // validated
    const glm::mat4 box_view = frame.view.view * decal.box;
    shader::DecalData& d = decals[i];
    d.box_to_clip = view_proj * decal.box;
    d.view_to_box = glm::inverse(box_view);
    d.axis_x = glm::vec4(glm::normalize(glm::vec3(box_view[0])), float(decal.material));
    d.axis_z = glm::vec4(glm::normalize(glm::vec3(box_view[2])), std::clamp(decal.opacity, 0.0f, 1.0f));
    d.fade = kind.fade;
    d.specular = kind.specular;
  }
}

void DecalPass::write_target_descriptors() {
  core_.write_image_descriptor(per_frame_->set, HALOGEN_BINDING_DECAL_DEPTH, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, core_.point_sampler,
                               core_.depth.depth_view(), kLightingDepthLayout);
}

void DecalPass::add(PassContext& pc) {
  const FrameDescription& frame = *core_.frame.desc;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (ResourceId rt : core_.frame.gbuffer) b.use(rt, use::color_blend);
        b.use(core_.frame.depth, use::depth_read_stencil_write);
        b.has_work(!frame.decals.empty() && !frame.opaque.empty(),
                   frame.decals.empty() ? "no decals" : "no geometry to receive them");
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void DecalPass::record(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  FrameStats& stats = *f.stats;
  core_.begin_gbuffer_load(cmd, core_.depth_read());
  set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  VkDescriptorSet sets[] = {core_.frame_set(), per_frame_->set};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 2, sets, 0, nullptr);
  const VkDeviceSize zero = 0;
  const VkBuffer cube = cube_vertices_.handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &cube, &zero);
  vkCmdBindIndexBuffer(cmd, cube_indices_.handle(), 0, VK_INDEX_TYPE_UINT16);
  vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, kDecalReceiverStencil);
  // Oldest first (newer ones land on top), as instanced runs: instances keep their order.
  // A run ends only where a decal that writes specular needs another blend constant (its
  // spec intensity); kinds that keep the surface's specular fit any run.
  const auto count = static_cast<uint32_t>(frame.decals.size());
  uint32_t first = 0;
  float run_spec = -1.0f;  // the run's blend constant; -1: none needed yet
  auto flush = [&](uint32_t end) {
    if (end == first) return;
    const float constants[4] = {0.0f, 0.0f, 0.0f, std::max(run_spec, 0.0f)};
    vkCmdSetBlendConstants(cmd, constants);
    vkCmdDrawIndexed(cmd, 36, end - first, 0, 0, first);
    stats.decal_draws += 1;
    first = end;
  };
  for (uint32_t i = 0; i < count; ++i) {
    const KindParams& kind = kinds_[frame.decals[i].material];
    if (kind.specular.z < 0.5f) continue;
    if (run_spec >= 0.0f && kind.specular.y != run_spec) flush(i);
    run_spec = kind.specular.y;
  }
  flush(count);
  stats.decals = count;
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
