// See prebaked_light.h.
#include "passes/prebaked_light.h"

#include <cstring>
#include <string>

#include "halogen/render/error.h"
#include "halogen/render/gpu_scene.h"
#include "halogen/render/ibl.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

// gbuffer_ibl.frag writes these numbers out.
static_assert(kIblMapSize == 8 && kIblRange == 2.0f);
constexpr VkFormat kAtlasFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr uint32_t kTilesPerRow = HALOGEN_IBL_ATLAS_TILES_PER_ROW;
constexpr uint32_t kAtlasWidth = kTilesPerRow * kIblMapSize;
constexpr uint32_t kMaxRows = 4096 / kIblMapSize;  // a 256 x 4096 atlas: 16384 maps
// Between frames the atlas stays sampled (the slot's set names it); a frame's copy waits for
// every earlier command of the queue (the previous frame's reads).
const ResourceUse kKeptSampled{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                               VK_ACCESS_2_NONE};
const ResourceUse kCopyInto{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT};

}  // namespace

PrebakedLight::PrebakedLight(Core& core) : core_(core) {
  constexpr VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
  constexpr VkDescriptorType ssbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  constexpr VkDescriptorType tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  constexpr VkShaderStageFlags vfs = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_IBL_ATLAS, tex, 1, fs, nullptr},
                                        {HALOGEN_BINDING_IBL_SH, ssbo, 1, fs, nullptr},
                                        {HALOGEN_BINDING_PREBAKED_DRAWS, ssbo, 1, vfs, nullptr},
                                        {HALOGEN_BINDING_LIGHTMAP_PAGES, tex, 1, fs, nullptr},
                                        {HALOGEN_BINDING_LIGHTMAP_UVS, ssbo, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr}});
  // The geometry pass's push constants: its layout and this one stay compatible for sets 0 and 1.
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, core_.material_layout, layout_}, kDrawIndexPushBytes);
  const uint32_t n = kMaxFramesInFlight;
  const VkDescriptorPoolSize sizes[] = {{tex, 2 * n}, {ssbo, 3 * n}};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = n;
  pi.poolSizeCount = 2;
  pi.pPoolSizes = sizes;
  VkDescriptorPool pool;
  HALOGEN_VK(vkCreateDescriptorPool(core_.ctx.device(), &pi, nullptr, &pool));
  pool_ = OwnedDescriptorPool(core_.ctx.device(), pool);
  sampler_ = make_sampler(core_.ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, false);
  ImageDesc d;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.array_view = true;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  no_pages_ = Image(core_.ctx, d);
  upload_image(core_.ctx, no_pages_, std::vector<std::byte>(8, std::byte{0}));
  const glm::vec4 no_uv(0.0f);
  no_uvs_ = upload_buffer(core_.ctx, std::as_bytes(std::span(&no_uv, 1)), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

void PrebakedLight::name_lightmaps(Slot& slot, const GpuLightmaps* lightmaps) {
  core_.write_image_descriptor(slot.set, HALOGEN_BINDING_LIGHTMAP_PAGES, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                               sampler_, lightmaps ? lightmaps->pages.view() : no_pages_.view(),
                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  core_.write_buffer_descriptor(slot.set, HALOGEN_BINDING_LIGHTMAP_UVS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                lightmaps ? lightmaps->uvs : no_uvs_, VK_WHOLE_SIZE);
  slot.named = lightmaps ? lightmaps->id : 0;
}

void PrebakedLight::make_atlas(Slot& slot, uint32_t rows) {
  ImageDesc d;
  d.width = kAtlasWidth;
  d.height = rows * kIblMapSize;
  d.format = kAtlasFormat;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  slot.atlas = Image(core_.ctx, d);
  slot.rows = rows;
  slot.staging = Buffer(core_.ctx, VkDeviceSize(d.width) * d.height * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  core_.ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, slot.atlas.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  core_.write_image_descriptor(slot.set, HALOGEN_BINDING_IBL_ATLAS, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler_,
                               slot.atlas.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void PrebakedLight::prepare(const FrameDescription& frame, const GpuScene& scene, const RendererSettings& settings) {
  maps_ = static_cast<uint32_t>(frame.ibl_maps.size());
  sh_ = !settings.ibl_map;
  const GpuLightmaps* lightmaps = scene.lightmaps();
  lightmapped_ = false;
  if (lightmaps) {
    format_ = lightmaps->format;
    for (const std::vector<DrawPart>* list : {&frame.opaque, &frame.weapon})
      for (const DrawPart& p : *list) lightmapped_ = lightmapped_ || p.lightmap != kNoLightmap;
  }
  if (maps_ == 0 && !lightmapped_) return;
  Slot& slot = *slots_;
  if (!slot.set) {  // the slot's first frame with the set: it, and every binding named
    VkDescriptorSetAllocateInfo a{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    a.descriptorPool = pool_;
    a.descriptorSetCount = 1;
    const VkDescriptorSetLayout l = layout_;
    a.pSetLayouts = &l;
    HALOGEN_VK(vkAllocateDescriptorSets(core_.ctx.device(), &a, &slot.set));
    make_atlas(slot, 1);
    name_lightmaps(slot, nullptr);
    core_.grow_storage_buffer(slot.sh, slot.sh_capacity, kShCoefficients * sizeof(glm::vec4), true, slot.set,
                              HALOGEN_BINDING_IBL_SH);
  }
  if (slot.named != (lightmaps ? lightmaps->id : 0)) name_lightmaps(slot, lightmaps);  // this slot's last frame has finished
  const uint32_t rows = (maps_ + kTilesPerRow - 1) / kTilesPerRow;
  if (rows > kMaxRows)
    throw Error("frame description: " + std::to_string(maps_) + " IBL maps; the atlas holds at most " +
                std::to_string(kMaxRows * kTilesPerRow));
  if (rows > slot.rows) make_atlas(slot, std::min(std::max(rows, 2 * slot.rows), kMaxRows));
  // The coefficients only where the shader reads them (`ibl_map` off); the set names the
  // buffer made with it either way. Then the draws' maps.
  if (sh_) {
    core_.grow_storage_buffer(slot.sh, slot.sh_capacity,
                              VkDeviceSize(std::max(maps_, 1u)) * kShCoefficients * sizeof(glm::vec4), true, slot.set,
                              HALOGEN_BINDING_IBL_SH);
    auto* sh = static_cast<glm::vec4*>(slot.sh.mapped());
    for (uint32_t m = 0; m < maps_; ++m)
      for (int i = 0; i < kShCoefficients; ++i) sh[m * kShCoefficients + i] = glm::vec4(frame.ibl_sh[m].c[i], 0.0f);
  }
  // Draw numbers as the passes count them: the opaque parts, the weapon's, the transparents'.
  const std::size_t draws = frame.opaque.size() + frame.weapon.size() + frame.transparent.size();
  core_.grow_storage_buffer(slot.draws, slot.draws_capacity, std::max<std::size_t>(draws, 1) * sizeof(glm::uvec2), true,
                            slot.set, HALOGEN_BINDING_PREBAKED_DRAWS);
  auto* index = static_cast<glm::uvec2*>(slot.draws.mapped());
  for (const std::vector<DrawPart>* list : {&frame.opaque, &frame.weapon})
    for (const DrawPart& part : *list) {
      int32_t uv = 0;
      if (part.lightmap != kNoLightmap)  // validated: a scene part with per-vertex UVs
        uv = lightmaps->part_first[std::size_t(part.lightmap)] - scene.primitives()[part.primitive].vertex_offset;
      *index++ = glm::uvec2(static_cast<uint32_t>(part.ibl), static_cast<uint32_t>(uv));
    }
  for (const TransparentPart& t : frame.transparent)  // the forward pass draws no lightmaps
    *index++ = glm::uvec2(static_cast<uint32_t>(t.part.ibl), 0u);
  if (sh_ || maps_ == 0) return;
  // Tile m at (m % kTilesPerRow, m / kTilesPerRow), its rows kAtlasWidth texels apart.
  auto* texels = static_cast<uint32_t*>(slot.staging.mapped());
  for (uint32_t m = 0; m < maps_; ++m) {
    uint32_t* tile = texels + std::size_t(m / kTilesPerRow) * kIblMapSize * kAtlasWidth + (m % kTilesPerRow) * kIblMapSize;
    for (uint32_t y = 0; y < kIblMapSize; ++y)
      std::memcpy(tile + std::size_t(y) * kAtlasWidth, frame.ibl_maps[m].data() + y * kIblMapSize, kIblMapSize * 4);
  }
}

void PrebakedLight::add(PassContext& pc) {
  atlas_id_ = 0;
  if (!active()) {
    pc.graph.add_pass(name(), [](PassBuilder& b) { b.has_work(false, "no IBL maps"); }, [](VkCommandBuffer) {});
    return;
  }
  Slot& slot = *slots_;
  if (sh_) {
    pc.graph.add_pass(name(), [](PassBuilder& b) { b.has_work(false, "IBL from SH coefficients: no atlas"); },
                      [](VkCommandBuffer) {});
    return;
  }
  atlas_id_ = pc.graph.import_image("IBL atlas", slot.atlas.handle(), VK_IMAGE_ASPECT_COLOR_BIT, kKeptSampled);
  pc.graph.keep(atlas_id_, use::sampled);
  const uint32_t rows = (maps_ + kTilesPerRow - 1) / kTilesPerRow;
  pc.graph.add_pass(
      name(), [&](PassBuilder& b) { b.use(atlas_id_, kCopyInto); },
      [&slot, rows](VkCommandBuffer cmd) {
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {kAtlasWidth, rows * kIblMapSize, 1};
        vkCmdCopyBufferToImage(cmd, slot.staging.handle(), slot.atlas.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                               &copy);
      });
}

void PrebakedLight::bind(VkCommandBuffer cmd) const { bind(cmd, pipeline_layout_, HALOGEN_SET_PREBAKED); }

void PrebakedLight::bind(VkCommandBuffer cmd, VkPipelineLayout layout, uint32_t index) const {
  const VkDescriptorSet set = slots_->set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, index, 1, &set, 0, nullptr);
}

}  // namespace halogen::render
