// See context.h. Instance -> messenger -> physical device -> device, in that order; the
// destructor undoes it in reverse.
#include "halogen/render/context.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

#include <malloc.h>

#include "halogen/render/log.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

int device_type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
  auto* counts = static_cast<ValidationCounts*>(user);
  const char* msg = data && data->pMessage ? data->pMessage : "(no message)";
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    counts->error.fetch_add(1, std::memory_order_relaxed);
    HALOGEN_LOG_ERROR("vulkan validation: %s", msg);
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    counts->warning.fetch_add(1, std::memory_order_relaxed);
    HALOGEN_LOG_WARN("vulkan validation: %s", msg);
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT) {
    counts->info.fetch_add(1, std::memory_order_relaxed);
  } else {
    counts->verbose.fetch_add(1, std::memory_order_relaxed);
  }
  return VK_FALSE;
}

bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name) {
  return std::any_of(list.begin(), list.end(),
                     [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::string version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

}  // namespace

Context::Context(const ContextDesc& desc) {
  try {
    create_instance(desc);
    std::string name = desc.device_name;
    if (name.empty()) {
      if (const char* env = std::getenv("HALOGEN_DEVICE")) name = env;
    }
    pick_physical_device(name);
    create_device(desc);
  } catch (...) {
    destroy();
    throw;
  }
}

Context::~Context() { destroy(); }

void Context::destroy() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    upload_pool_.reset();
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

void Context::create_instance(const ContextDesc& desc) {
  const char* env = std::getenv("HALOGEN_VALIDATION");
  const bool sync = desc.sync_validation || (env && std::strcmp(env, "sync") == 0);
  const bool validation = desc.validation || sync || env_flag("HALOGEN_VALIDATION");

  uint32_t loader_version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS || loader_version < VK_API_VERSION_1_3)
    throw Error("the Vulkan loader offers " + version_string(loader_version) + "; Halogen needs Vulkan 1.3");

  std::vector<const char*> layers;
  if (validation) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> available(count);
    vkEnumerateInstanceLayerProperties(&count, available.data());
    auto it = std::find_if(available.begin(), available.end(),
                           [](const VkLayerProperties& l) { return std::strcmp(l.layerName, kValidationLayer) == 0; });
    if (it == available.end())
      throw Error(std::string("validation was requested but ") + kValidationLayer +
                  " is not installed (apt-get install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    validation_layer_ = std::string(kValidationLayer) + " " + version_string(it->specVersion) + " (impl " +
                        std::to_string(it->implementationVersion) + ")";
  }

  std::vector<const char*> extensions;
  for (const std::string& e : desc.instance_extensions) extensions.push_back(e.c_str());
  if (validation) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (sync) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);  // the layer provides it

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "Halogen";
  app.pEngineName = "Halogen";
  app.apiVersion = VK_API_VERSION_1_3;

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT |
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = debug_callback;
  messenger_info.pUserData = &counts_;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (validation) info.pNext = &messenger_info;  // also catches instance creation itself
  // Synchronization validation: the layer tracks every access and reports hazards as errors.
  const VkValidationFeatureEnableEXT sync_feature = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync_feature;
  if (sync) {
    features.pNext = info.pNext;
    info.pNext = &features;
    validation_layer_ += " with synchronization validation";
  }

  VkResult result = vkCreateInstance(&info, nullptr, &instance_);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw Error("no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); install "
                "mesa-vulkan-drivers or check VK_ICD_FILENAMES / VK_DRIVER_FILES");
  HALOGEN_VK(result);

  if (validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw Error("validation layer loaded but vkCreateDebugUtilsMessengerEXT is missing");
    HALOGEN_VK(create(instance_, &messenger_info, nullptr, &messenger_));
  }
}

void Context::pick_physical_device(const std::string& name_override) {
  uint32_t count = 0;
  VkResult result = vkEnumeratePhysicalDevices(instance_, &count, nullptr);
  if (result == VK_ERROR_INITIALIZATION_FAILED || count == 0)
    throw Error("no Vulkan device found; install mesa-vulkan-drivers (lavapipe) or check VK_ICD_FILENAMES / "
                "VK_DRIVER_FILES");
  HALOGEN_VK(result);
  std::vector<VkPhysicalDevice> devices(count);
  HALOGEN_VK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));

  const std::string wanted = lower(name_override);
  std::string seen;
  int best_rank = -1;
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    seen += std::string(seen.empty() ? "" : ", ") + "'" + p.deviceName + "'";
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    if (!wanted.empty() && lower(p.deviceName).find(wanted) == std::string::npos) continue;
    uint32_t qcount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qcount, nullptr);
    std::vector<VkQueueFamilyProperties> families(qcount);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qcount, families.data());
    for (uint32_t q = 0; q < qcount; ++q) {
      if (!(families[q].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
      int rank = device_type_rank(p.deviceType);
      if (rank > best_rank) {
        best_rank = rank;
        physical_device_ = d;
        queue_family_ = q;
        info_.timestamps = families[q].timestampValidBits > 0;
      }
      break;
    }
  }
  if (!physical_device_) {
    if (!wanted.empty())
      throw Error("no Vulkan 1.3 device with graphics matches the name '" + name_override + "' (found: " + seen + ")");
    throw Error("no Vulkan 1.3 device with a graphics queue (found: " + seen + ")");
  }

  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &driver;
  vkGetPhysicalDeviceProperties2(physical_device_, &props2);
  properties_ = props2.properties;
  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);

  info_.name = properties_.deviceName;
  info_.driver = std::string(driver.driverName) + ": " + driver.driverInfo;
  info_.type = device_type_name(properties_.deviceType);
  info_.api_version = properties_.apiVersion;
  info_.vendor_id = properties_.vendorID;
  info_.device_id = properties_.deviceID;
  std::copy(std::begin(properties_.pipelineCacheUUID), std::end(properties_.pipelineCacheUUID),
            info_.pipeline_cache_uuid.begin());
  info_.timestamp_period_ns = properties_.limits.timestampPeriod;
  info_.timestamps = info_.timestamps && properties_.limits.timestampComputeAndGraphics;
  const VkPhysicalDeviceLimits& limits = properties_.limits;
  info_.sample_counts = limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts &
                        limits.framebufferStencilSampleCounts & limits.sampledImageColorSampleCounts &
                        limits.sampledImageDepthSampleCounts;

  if (properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) {
    // lavapipe mallocs and frees its vertex-shading buffers on every draw. glibc serves blocks
    // above M_MMAP_THRESHOLD with mmap/munmap, so each frame page-faults them in again: with
    // FlightHelmet that made the geometry pass 7x slower (docs/BENCHMARKS.md). Keeping freed
    // memory in the heap removes the churn. Process-wide, set once, only for CPU devices.
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }

  for (VkFormat f : {VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D32_SFLOAT_S8_UINT}) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(physical_device_, f, &fp);
    constexpr VkFormatFeatureFlags need =
        VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT;
    if ((fp.optimalTilingFeatures & need) == need) {
      depth_stencil_format_ = f;
      break;
    }
  }
  if (depth_stencil_format_ == VK_FORMAT_UNDEFINED)
    throw Error(std::string("device '") + info_.name + "' has no sampleable depth-stencil format");
}

void Context::create_device(const ContextDesc& desc) {
  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(physical_device_, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> available(count);
  vkEnumerateDeviceExtensionProperties(physical_device_, nullptr, &count, available.data());

  std::vector<const char*> extensions;
  if (desc.swapchain) {
    if (!has_extension(available, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
      throw Error("device '" + info_.name + "' has no VK_KHR_swapchain; run headless instead");
    extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  }
  info_.conditional_rendering = has_extension(available, VK_EXT_CONDITIONAL_RENDERING_EXTENSION_NAME);
  if (info_.conditional_rendering) extensions.push_back(VK_EXT_CONDITIONAL_RENDERING_EXTENSION_NAME);
  info_.post_depth_coverage = has_extension(available, VK_EXT_POST_DEPTH_COVERAGE_EXTENSION_NAME);
  if (info_.post_depth_coverage) extensions.push_back(VK_EXT_POST_DEPTH_COVERAGE_EXTENSION_NAME);

  VkPhysicalDeviceConditionalRenderingFeaturesEXT conditional{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONDITIONAL_RENDERING_FEATURES_EXT};
  VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.pNext = &v12;
  v12.pNext = &v13;
  if (info_.conditional_rendering) v13.pNext = &conditional;
  vkGetPhysicalDeviceFeatures2(physical_device_, &features);
  if (!v13.dynamicRendering || !v13.synchronization2)
    throw Error("device '" + info_.name + "' lacks dynamicRendering or synchronization2");
  if (!features.features.independentBlend)  // the decal pass blends each G-buffer target its own way
    throw Error("device '" + info_.name + "' lacks independentBlend");

  // Enable exactly what Halogen uses, not everything the device offers.
  VkPhysicalDeviceFeatures2 enable{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features enable12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features enable13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceConditionalRenderingFeaturesEXT enable_conditional{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONDITIONAL_RENDERING_FEATURES_EXT};
  enable.pNext = &enable12;
  enable12.pNext = &enable13;
  enable.features.samplerAnisotropy = features.features.samplerAnisotropy;
  enable.features.sampleRateShading = features.features.sampleRateShading;
  info_.sample_rate_shading = features.features.sampleRateShading;
  enable.features.shaderStorageImageMultisample = features.features.shaderStorageImageMultisample;
  info_.storage_image_multisample = features.features.shaderStorageImageMultisample;
  enable.features.occlusionQueryPrecise = features.features.occlusionQueryPrecise;
  enable.features.fillModeNonSolid = features.features.fillModeNonSolid;
  enable.features.depthClamp = features.features.depthClamp;
  enable.features.independentBlend = VK_TRUE;
  enable.features.shaderStorageImageWriteWithoutFormat = features.features.shaderStorageImageWriteWithoutFormat;
  info_.depth_clamp = features.features.depthClamp;
  info_.precise_occlusion = features.features.occlusionQueryPrecise;
  enable.features.pipelineStatisticsQuery = features.features.pipelineStatisticsQuery;
  info_.pipeline_statistics = features.features.pipelineStatisticsQuery;
  enable12.hostQueryReset = v12.hostQueryReset;
  enable12.scalarBlockLayout = v12.scalarBlockLayout;
  enable13.dynamicRendering = VK_TRUE;
  enable13.synchronization2 = VK_TRUE;
  enable13.maintenance4 = v13.maintenance4;
  if (info_.conditional_rendering) {
    enable_conditional.conditionalRendering = conditional.conditionalRendering;
    enable13.pNext = &enable_conditional;
  }

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = &enable;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue_info;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  HALOGEN_VK(vkCreateDevice(physical_device_, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  if (info_.conditional_rendering) {
    cmd_begin_conditional_rendering = reinterpret_cast<PFN_vkCmdBeginConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdBeginConditionalRenderingEXT"));
    cmd_end_conditional_rendering = reinterpret_cast<PFN_vkCmdEndConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdEndConditionalRenderingEXT"));
  }

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool_info.queueFamilyIndex = queue_family_;
  VkCommandPool pool;
  HALOGEN_VK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool));
  upload_pool_ = OwnedCommandPool(device_, pool);

  HALOGEN_LOG_INFO("device '%s' (%s), driver %s, Vulkan %s%s", info_.name.c_str(), info_.type.c_str(),
                   info_.driver.c_str(), version_string(info_.api_version).c_str(),
                   validation_layer_.empty() ? "" : (", validation: " + validation_layer_).c_str());
}

uint32_t Context::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i) {
    if ((type_bits & (1u << i)) && (memory_properties_.memoryTypes[i].propertyFlags & required) == required)
      return i;
  }
  throw Error("no Vulkan memory type with the required properties");
}

void Context::submit_and_wait(const std::function<void(VkCommandBuffer)>& record) const {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = upload_pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd;
  HALOGEN_VK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
  struct FreeOnExit {
    VkDevice device;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    ~FreeOnExit() { vkFreeCommandBuffers(device, pool, 1, &cmd); }
  } free_on_exit{device_, upload_pool_, cmd};

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  HALOGEN_VK(vkBeginCommandBuffer(cmd, &begin));
  record(cmd);
  HALOGEN_VK(vkEndCommandBuffer(cmd));

  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence raw_fence;
  HALOGEN_VK(vkCreateFence(device_, &fence_info, nullptr, &raw_fence));
  OwnedFence fence(device_, raw_fence);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  HALOGEN_VK(vkQueueSubmit(queue_, 1, &submit, fence));
  HALOGEN_VK(vkWaitForFences(device_, 1, &raw_fence, VK_TRUE, UINT64_MAX));
}

std::string sample_count_list(VkSampleCountFlags counts) {
  std::string out;
  for (uint32_t bit = 1; bit <= VK_SAMPLE_COUNT_64_BIT; bit <<= 1)
    if (counts & bit) out += (out.empty() ? "" : ", ") + std::to_string(bit);
  return out.empty() ? "none" : out;
}

}  // namespace halogen::render
