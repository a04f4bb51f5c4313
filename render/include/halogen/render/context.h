// Context: the Vulkan instance, the chosen physical device, the logical device and its one
// graphics queue. Created once per process by the sandbox, tests and benchmarks; everything in
// render/ takes a Context&. Headless and windowed use the same Context (windowed only adds the
// surface instance extensions).
//
// Device choice: discrete GPU > integrated GPU > virtual GPU > CPU (lavapipe), unless a name
// override is given (ContextDesc::device_name, or the HALOGEN_DEVICE environment variable): a
// case-insensitive substring of VkPhysicalDeviceProperties::deviceName.
//
// Validation: debug builds, ContextDesc::validation or HALOGEN_VALIDATION=1 enable VK_LAYER_KHRONOS_validation
// and a debug messenger that counts messages by severity (validation_counts()). Tests fail on
// any error it counts. ContextDesc::sync_validation or HALOGEN_VALIDATION=sync also turns on the
// layer's synchronization validation (hazards between commands, reported as errors: the ctest
// label `sync`).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "halogen/render/vk_owned.h"

namespace halogen::render {

#ifdef NDEBUG
inline constexpr bool kValidationByDefault = false;
#else
inline constexpr bool kValidationByDefault = true;  // debug builds always validate
#endif

struct ContextDesc {
  bool validation = kValidationByDefault;
  bool sync_validation = false;                  // implies validation
  std::string device_name;                       // empty: pick the best device
  std::vector<std::string> instance_extensions;  // e.g. what GLFW needs for a surface
  bool swapchain = false;                        // enable VK_KHR_swapchain on the device
};

struct DeviceInfo {
  std::string name;
  std::string driver;  // driverName + driverInfo, e.g. "llvmpipe: Mesa 22.3.6 (LLVM 15.0.6)"
  std::string type;    // "discrete", "integrated", "virtual", "cpu", "other"
  uint32_t api_version = 0;
  uint32_t vendor_id = 0;
  uint32_t device_id = 0;
  std::array<uint8_t, VK_UUID_SIZE> pipeline_cache_uuid{};
  float timestamp_period_ns = 1.0f;
  bool timestamps = false;
  bool conditional_rendering = false;  // VK_EXT_conditional_rendering
  bool depth_clamp = false;
  bool precise_occlusion = false;  // occlusion queries count samples exactly
  // Pipeline statistics queries: what the device ran (vertex and fragment shader invocations),
  // FrameStats' observed counts.
  bool pipeline_statistics = false;
  // Multisampling (issue 24, docs/plans/msaa.md): the sample counts that colour, depth and
  // stencil attachments and sampled colour and depth images all support (lavapipe: 1 and 4),
  // per-sample shading (GraphicsPipelineDesc::sample_shading), and multisampled storage images
  // (shaderStorageImageMultisample, enabled when present). VK_EXT_post_depth_coverage (enabled
  // when present): a pixel-rate shader's sample mask after the depth and stencil tests, which
  // the talk's MSAA lighting loop (MsaaLighting::talk) needs.
  VkSampleCountFlags sample_counts = VK_SAMPLE_COUNT_1_BIT;
  bool sample_rate_shading = false;
  bool storage_image_multisample = false;
  bool post_depth_coverage = false;
};

// "1, 4": the counts of `counts` (DeviceInfo::sample_counts), for messages.
std::string sample_count_list(VkSampleCountFlags counts);

// Counts of debug-messenger callbacks, by severity. Atomic because the layer may call back
// from any thread that records or submits.
struct ValidationCounts {
  std::atomic<uint32_t> verbose{0};
  std::atomic<uint32_t> info{0};
  std::atomic<uint32_t> warning{0};
  std::atomic<uint32_t> error{0};
};

class Context {
 public:
  explicit Context(const ContextDesc& desc);  // throws render::Error with a one-line reason
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }

  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }
  const ValidationCounts& validation_counts() const { return counts_; }
  std::string validation_layer_description() const { return validation_layer_; }

  // The D24S8 format the talk uses when the device has it, otherwise D32_SFLOAT_S8_UINT.
  VkFormat depth_stencil_format() const { return depth_stencil_format_; }

  // Index of a memory type allowed by type_bits with all of `required`; throws if none.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;

  // Records commands into a fresh command buffer, submits them and waits. For uploads,
  // readbacks and one-off work; per-frame work records its own command buffers.
  void submit_and_wait(const std::function<void(VkCommandBuffer)>& record) const;

  // vkGetDeviceProcAddr'd extension entry points, null when the extension is absent.
  PFN_vkCmdBeginConditionalRenderingEXT cmd_begin_conditional_rendering = nullptr;
  PFN_vkCmdEndConditionalRenderingEXT cmd_end_conditional_rendering = nullptr;

 private:
  void create_instance(const ContextDesc& desc);
  void pick_physical_device(const std::string& name_override);
  void create_device(const ContextDesc& desc);
  void destroy();

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_properties_{};
  VkFormat depth_stencil_format_ = VK_FORMAT_UNDEFINED;
  DeviceInfo info_;
  std::string validation_layer_;
  OwnedCommandPool upload_pool_;
  ValidationCounts counts_;
};

}  // namespace halogen::render
