// Buffers and images with their device memory, owned together. One allocation per resource:
// Halogen's resource counts are small (hundreds), far below maxMemoryAllocationCount.
// Used by the renderer, the glTF uploader and the readback path.
#pragma once

#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "halogen/render/vk_owned.h"

namespace halogen::render {

class Context;

class Buffer {
 public:
  Buffer() = default;
  // `host_visible`: mapped for the buffer's lifetime (coherent); otherwise device-local.
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }
  explicit operator bool() const { return static_cast<bool>(buffer_); }

 private:
  OwnedBuffer buffer_;
  OwnedMemory memory_;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

struct ImageDesc {
  uint32_t width = 1;
  uint32_t height = 1;
  uint32_t depth = 1;  // above 1: a 3D image and view (one layer; the post pass's colour LUTs)
  uint32_t mip_levels = 1;
  uint32_t layers = 1;
  bool array_view = false;  // the view is a 2D array even with one layer (more layers: always)
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  // Not UNDEFINED: the image also gets storage_view() in this format (a compute shader's
  // image load/store). A format of the same size class as `format` without storage support
  // itself (an sRGB target seen as UNORM) makes the image mutable-format, its default view
  // used for everything but storage.
  VkFormat storage_format = VK_FORMAT_UNDEFINED;
};

// A 2D image (or array) with memory and a default view over all of it.
class Image {
 public:
  Image() = default;
  Image(const Context& ctx, const ImageDesc& desc);

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  // A view of a single aspect, e.g. DEPTH of a depth-stencil image for sampling.
  VkImageView depth_view() const { return depth_view_ ? depth_view_.get() : view_.get(); }
  // The view in ImageDesc::storage_format (null without one).
  VkImageView storage_view() const { return storage_view_ ? storage_view_.get() : VK_NULL_HANDLE; }
  const ImageDesc& desc() const { return desc_; }
  VkImageAspectFlags aspect() const { return aspect_; }
  explicit operator bool() const { return static_cast<bool>(image_); }

 private:
  OwnedImage image_;
  OwnedMemory memory_;
  OwnedImageView view_;
  OwnedImageView depth_view_;
  OwnedImageView storage_view_;
  ImageDesc desc_;
  VkImageAspectFlags aspect_ = VK_IMAGE_ASPECT_COLOR_BIT;
};

VkImageAspectFlags aspect_of(VkFormat format);
bool is_depth_format(VkFormat format);

// One synchronization2 image barrier over all mips and layers of `image`.
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                   VkImageLayout to, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
// A global memory barrier (no layout, no resource): writes of `src_access` in `src_stage`
// made visible to `dst_access` in `dst_stage`.
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

// Uploads tightly packed texels into mip 0 of every layer of `image` (layer after layer), then
// builds the rest of the mip chain with linear blits, leaving the image in
// SHADER_READ_ONLY_OPTIMAL. Blocks until the copy is done.
void upload_image(const Context& ctx, const Image& image, std::span<const std::byte> texels);

// Copies `data` into a new device-local buffer through a staging buffer.
Buffer upload_buffer(const Context& ctx, std::span<const std::byte> data, VkBufferUsageFlags usage);

uint32_t mip_count(uint32_t width, uint32_t height);
uint32_t bytes_per_texel(VkFormat format);

}  // namespace halogen::render
