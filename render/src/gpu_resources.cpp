// See gpu_resources.h.
#include "halogen/render/gpu_resources.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "halogen/render/context.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

// One dedicated allocation of a memory type with `properties` (see the header: counts are small).
OwnedMemory allocate(const Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags properties) {
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = ctx.memory_type(req.memoryTypeBits, properties);
  VkDeviceMemory mem;
  HALOGEN_VK(vkAllocateMemory(ctx.device(), &alloc, nullptr, &mem));
  return OwnedMemory(ctx.device(), mem);
}

}  // namespace

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible) : size_(size) {
  VkDevice dev = ctx.device();
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = std::max<VkDeviceSize>(size, 4);
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer raw;
  HALOGEN_VK(vkCreateBuffer(dev, &info, nullptr, &raw));
  buffer_ = OwnedBuffer(dev, raw);

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev, raw, &req);
  memory_ = allocate(ctx, req, host_visible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                            : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  HALOGEN_VK(vkBindBufferMemory(dev, raw, memory_, 0));
  if (host_visible) HALOGEN_VK(vkMapMemory(dev, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
}

bool is_depth_format(VkFormat format) {
  switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT:
    case VK_FORMAT_D16_UNORM_S8_UINT:
    case VK_FORMAT_X8_D24_UNORM_PACK32:
      return true;
    default:
      return false;
  }
}

VkImageAspectFlags aspect_of(VkFormat format) {
  switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_X8_D24_UNORM_PACK32:
      return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT:
    case VK_FORMAT_D16_UNORM_S8_UINT:
      return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    default:
      return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

uint32_t bytes_per_texel(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM: return 1;
    case VK_FORMAT_R8G8_UNORM: return 2;
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    case VK_FORMAT_R32_SFLOAT: return 4;
    default: return 4;  // RGBA8 family, R16G16, D24S8 depth copies
  }
}

Image::Image(const Context& ctx, const ImageDesc& desc) : desc_(desc), aspect_(aspect_of(desc.format)) {
  VkDevice dev = ctx.device();
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  const bool volume = desc.depth > 1;
  info.imageType = volume ? VK_IMAGE_TYPE_3D : VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, desc.depth};
  info.mipLevels = desc.mip_levels;
  info.arrayLayers = desc.layers;
  info.samples = desc.samples;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  const bool storage = desc.storage_format != VK_FORMAT_UNDEFINED;
  const bool mutable_format = storage && desc.storage_format != desc.format;
  info.usage = desc.usage | (storage ? VK_IMAGE_USAGE_STORAGE_BIT : 0);
  // The storage usage is checked against the storage view's format, not the image's.
  if (mutable_format) info.flags = VK_IMAGE_CREATE_MUTABLE_FORMAT_BIT | VK_IMAGE_CREATE_EXTENDED_USAGE_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage raw;
  HALOGEN_VK(vkCreateImage(dev, &info, nullptr, &raw));
  image_ = OwnedImage(dev, raw);

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, raw, &req);
  memory_ = allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  HALOGEN_VK(vkBindImageMemory(dev, raw, memory_, 0));

  auto make_view = [&](VkImageAspectFlags aspect, VkFormat format = VK_FORMAT_UNDEFINED, VkImageUsageFlags usage = 0) {
    VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    VkImageViewUsageCreateInfo view_usage{VK_STRUCTURE_TYPE_IMAGE_VIEW_USAGE_CREATE_INFO};
    if (usage) {
      view_usage.usage = usage;
      v.pNext = &view_usage;
    }
    v.image = raw;
    v.viewType = volume                                  ? VK_IMAGE_VIEW_TYPE_3D
                 : desc.layers > 1 || desc.array_view ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                      : VK_IMAGE_VIEW_TYPE_2D;
    v.format = format != VK_FORMAT_UNDEFINED ? format : desc.format;
    v.subresourceRange = {aspect, 0, desc.mip_levels, 0, desc.layers};
    VkImageView view;
    HALOGEN_VK(vkCreateImageView(dev, &v, nullptr, &view));
    return OwnedImageView(dev, view);
  };
  // A mutable-format image's default view leaves the storage usage to the storage view.
  view_ = make_view(aspect_, VK_FORMAT_UNDEFINED, mutable_format ? desc.usage : 0);
  if (storage) storage_view_ = make_view(aspect_, desc.storage_format, mutable_format ? VK_IMAGE_USAGE_STORAGE_BIT : 0);
  if (aspect_ == (VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT) &&
      (desc.usage & VK_IMAGE_USAGE_SAMPLED_BIT))
    depth_view_ = make_view(VK_IMAGE_ASPECT_DEPTH_BIT);
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                   VkImageLayout to, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.memoryBarrierCount = 1;
  dep.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

uint32_t mip_count(uint32_t width, uint32_t height) {
  return static_cast<uint32_t>(std::bit_width(std::max(width, height)));
}

void upload_image(const Context& ctx, const Image& image, std::span<const std::byte> texels) {
  Buffer staging(ctx, texels.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped(), texels.data(), texels.size());
  const ImageDesc& d = image.desc();
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, d.layers};
    copy.imageExtent = {d.width, d.height, 1};
    vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);

    // Each level: make level-1 a blit source, blit it down into level.
    int32_t w = static_cast<int32_t>(d.width), h = static_cast<int32_t>(d.height);
    for (uint32_t level = 1; level < d.mip_levels; ++level) {
      VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
      b.srcStageMask = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
      b.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
      b.dstStageMask = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
      b.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
      b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
      b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      b.image = image.handle();
      b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 1, 0, d.layers};
      VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      dep.imageMemoryBarrierCount = 1;
      dep.pImageMemoryBarriers = &b;
      vkCmdPipelineBarrier2(cmd, &dep);

      VkImageBlit blit{};
      blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, d.layers};
      blit.srcOffsets[1] = {w, h, 1};
      w = std::max(1, w / 2);
      h = std::max(1, h / 2);
      blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, d.layers};
      blit.dstOffsets[1] = {w, h, 1};
      vkCmdBlitImage(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image.handle(),
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
    }
    // Levels 0..n-2 are TRANSFER_SRC, the last is TRANSFER_DST: move each to shader-read.
    VkImageMemoryBarrier2 b[2]{};
    for (auto& x : b) {
      x.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2;
      x.srcStageMask = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
      x.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT;
      x.dstStageMask = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
      x.dstAccessMask = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
      x.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
      x.srcQueueFamilyIndex = x.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      x.image = image.handle();
    }
    uint32_t count = 0;
    if (d.mip_levels > 1) {
      b[count].oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      b[count].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, d.mip_levels - 1, 0, d.layers};
      ++count;
    }
    b[count].oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b[count].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, d.mip_levels - 1, 1, 0, d.layers};
    ++count;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = count;
    dep.pImageMemoryBarriers = b;
    vkCmdPipelineBarrier2(cmd, &dep);
  });
}

Buffer upload_buffer(const Context& ctx, std::span<const std::byte> data, VkBufferUsageFlags usage) {
  Buffer staging(ctx, data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped(), data.data(), data.size());
  Buffer buffer(ctx, data.size(), usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, data.size()};
    vkCmdCopyBuffer(cmd, staging.handle(), buffer.handle(), 1, &region);
  });
  return buffer;
}

}  // namespace halogen::render
