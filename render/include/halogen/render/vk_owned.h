// Owned<T, Destroy>: the RAII owner of one device-level Vulkan handle. Every vkDestroy*/vkFree*
// call in Halogen goes through one of these, so lifetimes follow C++ scopes and moves, and each
// kind counts its live handles (live_vulkan_objects(): the soak test's leak check).
#pragma once

#include <atomic>
#include <cstdint>
#include <utility>

#include <vulkan/vulkan.h>

namespace halogen::render {

template <typename T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class Owned {
 public:
  Owned() = default;
  Owned(VkDevice device, T handle) : device_(device), handle_(handle) {
    if (handle_ != VK_NULL_HANDLE) live_.fetch_add(1, std::memory_order_relaxed);
  }
  Owned(Owned&& other) noexcept
      : device_(other.device_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  Owned& operator=(Owned&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = other.device_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { reset(); }

  void reset() {
    if (handle_ != VK_NULL_HANDLE) {
      Destroy(device_, handle_, nullptr);
      live_.fetch_sub(1, std::memory_order_relaxed);
    }
    handle_ = VK_NULL_HANDLE;
  }
  // Handles of this kind alive now, in the whole process.
  static int64_t live() { return live_.load(std::memory_order_relaxed); }
  T get() const { return handle_; }
  operator T() const { return handle_; }  // NOLINT: handles pass straight into vk calls
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_ = VK_NULL_HANDLE;
  static inline std::atomic<int64_t> live_{0};
};

using OwnedBuffer = Owned<VkBuffer, vkDestroyBuffer>;
using OwnedImage = Owned<VkImage, vkDestroyImage>;
using OwnedImageView = Owned<VkImageView, vkDestroyImageView>;
using OwnedMemory = Owned<VkDeviceMemory, vkFreeMemory>;
using OwnedSampler = Owned<VkSampler, vkDestroySampler>;
using OwnedShaderModule = Owned<VkShaderModule, vkDestroyShaderModule>;
using OwnedPipeline = Owned<VkPipeline, vkDestroyPipeline>;
using OwnedPipelineLayout = Owned<VkPipelineLayout, vkDestroyPipelineLayout>;
using OwnedPipelineCache = Owned<VkPipelineCache, vkDestroyPipelineCache>;
using OwnedDescriptorSetLayout = Owned<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using OwnedDescriptorPool = Owned<VkDescriptorPool, vkDestroyDescriptorPool>;
using OwnedCommandPool = Owned<VkCommandPool, vkDestroyCommandPool>;
using OwnedFence = Owned<VkFence, vkDestroyFence>;
using OwnedSemaphore = Owned<VkSemaphore, vkDestroySemaphore>;
using OwnedQueryPool = Owned<VkQueryPool, vkDestroyQueryPool>;
using OwnedSwapchain = Owned<VkSwapchainKHR, vkDestroySwapchainKHR>;
using OwnedRenderPass = Owned<VkRenderPass, vkDestroyRenderPass>;
using OwnedFramebuffer = Owned<VkFramebuffer, vkDestroyFramebuffer>;

// Live device objects by kind (descriptor sets live inside their pools and are counted with
// them: a set allocated per frame would exhaust its pool, which then fails loudly).
struct VulkanObjectCounts {
  int64_t buffers, images, image_views, memory, samplers, pipelines, pipeline_layouts, descriptor_set_layouts,
      descriptor_pools, command_pools, fences, semaphores, query_pools;
  int64_t total() const {
    return buffers + images + image_views + memory + samplers + pipelines + pipeline_layouts + descriptor_set_layouts +
           descriptor_pools + command_pools + fences + semaphores + query_pools;
  }
};
inline VulkanObjectCounts live_vulkan_objects() {
  return {OwnedBuffer::live(),         OwnedImage::live(),          OwnedImageView::live(),
          OwnedMemory::live(),         OwnedSampler::live(),        OwnedPipeline::live(),
          OwnedPipelineLayout::live(), OwnedDescriptorSetLayout::live(), OwnedDescriptorPool::live(),
          OwnedCommandPool::live(),    OwnedFence::live(),          OwnedSemaphore::live(),
          OwnedQueryPool::live()};
}

}  // namespace halogen::render
