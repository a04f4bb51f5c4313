// See gpu_scene.h.
#include "halogen/render/gpu_scene.h"

#include <atomic>
#include <cstring>

#include "halogen/render/context.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/shared/shader_interface.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

constexpr uint32_t kMaterialTextures = 5;  // base colour, normal, metal-rough, occlusion, emissive

Image make_texture(const Context& ctx, const HostImage& image, bool srgb) {
  ImageDesc d;
  d.width = image.width;
  d.height = image.height;
  d.mip_levels = mip_count(image.width, image.height);
  d.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  Image tex(ctx, d);
  upload_image(ctx, tex, image.pixels);
  return tex;
}

HostImage solid(uint8_t r, uint8_t g, uint8_t b) {
  HostImage img;
  img.width = img.height = 1;
  img.pixels = {std::byte{r}, std::byte{g}, std::byte{b}, std::byte{255}};
  return img;
}

}  // namespace

GpuScene::GpuScene(const Context& ctx, const SceneAsset& asset, VkDescriptorSetLayout material_layout,
                   VkSampler sampler) {
  static std::atomic<uint64_t> uploads{0};
  id_ = ++uploads;
  vertices_ = upload_buffer(ctx, std::as_bytes(std::span(asset.vertices)), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  indices_ = upload_buffer(ctx, std::as_bytes(std::span(asset.indices)), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);

  for (const MeshAsset& mesh : asset.meshes) {
    mesh_first_primitive_.push_back(static_cast<uint32_t>(primitives_.size()));
    for (const PrimitiveAsset& p : mesh.primitives)
      primitives_.push_back({p.first_index, p.index_count, p.vertex_offset, p.material, p.bounds, p.vertex_count});
  }
  mesh_first_primitive_.push_back(static_cast<uint32_t>(primitives_.size()));

  for (const TextureAsset& t : asset.textures) textures_.push_back(make_texture(ctx, t.image, t.srgb));
  const uint32_t white = static_cast<uint32_t>(textures_.size());
  textures_.push_back(make_texture(ctx, solid(255, 255, 255), false));
  const uint32_t flat_normal = static_cast<uint32_t>(textures_.size());
  textures_.push_back(make_texture(ctx, solid(128, 128, 255), false));

  const std::size_t align = ctx.properties().limits.minUniformBufferOffsetAlignment;
  const std::size_t slot = (sizeof(shader::MaterialData) + align - 1) / align * align;
  const uint32_t count = static_cast<uint32_t>(asset.materials.size());
  std::vector<std::byte> data(slot * std::max<uint32_t>(count, 1));
  alpha_masked_.assign(count, 0);
  for (uint32_t i = 0; i < count; ++i) {
    const MaterialAsset& m = asset.materials[i];
    alpha_masked_[i] = m.alpha_mask ? 1 : 0;
    shader::MaterialData md{};
    md.base_color = m.base_color;
    md.emissive = glm::vec4(m.emissive, 0.0f);
    md.params = glm::vec4(m.metallic, m.roughness, m.normal_scale, m.occlusion_strength);
    md.flags = glm::vec4(m.alpha_mask ? m.alpha_cutoff : 0.0f, m.sun_occlusion, m.normal_texture == kNoTexture ? 0.0f : 1.0f, 0.0f);
    std::memcpy(data.data() + i * slot, &md, sizeof md);
  }
  materials_ = upload_buffer(ctx, data, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);

  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, std::max<uint32_t>(count, 1)},
                                  {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                   std::max<uint32_t>(count, 1) * kMaterialTextures}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = std::max<uint32_t>(count, 1);
  pool_info.poolSizeCount = 2;
  pool_info.pPoolSizes = sizes;
  VkDescriptorPool pool;
  HALOGEN_VK(vkCreateDescriptorPool(ctx.device(), &pool_info, nullptr, &pool));
  pool_ = OwnedDescriptorPool(ctx.device(), pool);

  material_sets_.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool_;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &material_layout;
    HALOGEN_VK(vkAllocateDescriptorSets(ctx.device(), &alloc, &material_sets_[i]));

    const MaterialAsset& m = asset.materials[i];
    const int32_t slots[kMaterialTextures] = {m.base_color_texture, m.normal_texture, m.metallic_roughness_texture,
                                              m.occlusion_texture, m.emissive_texture};
    VkDescriptorBufferInfo buffer_info{materials_.handle(), i * slot, sizeof(shader::MaterialData)};
    VkDescriptorImageInfo images[kMaterialTextures];
    for (uint32_t t = 0; t < kMaterialTextures; ++t) {
      const uint32_t fallback = t == 1 ? flat_normal : white;
      const uint32_t tex = slots[t] == kNoTexture ? fallback : static_cast<uint32_t>(slots[t]);
      images[t] = {sampler, textures_[tex].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    }
    VkWriteDescriptorSet writes[2]{};
    writes[0] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[0].dstSet = material_sets_[i];
    writes[0].dstBinding = 0;
    writes[0].descriptorCount = 1;
    writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    writes[0].pBufferInfo = &buffer_info;
    writes[1] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[1].dstSet = material_sets_[i];
    writes[1].dstBinding = 1;
    writes[1].descriptorCount = kMaterialTextures;
    writes[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    writes[1].pImageInfo = images;
    vkUpdateDescriptorSets(ctx.device(), 2, writes, 0, nullptr);
  }
}

void GpuScene::append_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out) const {
  append_asset_draws(asset, transform, out);
}

}  // namespace halogen::render
