#include "halogen/render/vk_check.h"

#include <cstring>

namespace halogen::render {

const char* vk_result_name(VkResult result) {
  switch (result) {
#define HALOGEN_CASE(r) \
  case r:               \
    return #r;
    HALOGEN_CASE(VK_SUCCESS)
    HALOGEN_CASE(VK_NOT_READY)
    HALOGEN_CASE(VK_TIMEOUT)
    HALOGEN_CASE(VK_INCOMPLETE)
    HALOGEN_CASE(VK_SUBOPTIMAL_KHR)
    HALOGEN_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    HALOGEN_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    HALOGEN_CASE(VK_ERROR_INITIALIZATION_FAILED)
    HALOGEN_CASE(VK_ERROR_DEVICE_LOST)
    HALOGEN_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    HALOGEN_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    HALOGEN_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    HALOGEN_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    HALOGEN_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    HALOGEN_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    HALOGEN_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    HALOGEN_CASE(VK_ERROR_FRAGMENTED_POOL)
    HALOGEN_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    HALOGEN_CASE(VK_ERROR_SURFACE_LOST_KHR)
    HALOGEN_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    HALOGEN_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    HALOGEN_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef HALOGEN_CASE
    default:
      return "VK_ERROR_UNKNOWN";
  }
}

void throw_vk_error(VkResult result, const char* call, const char* file, int line) {
  const char* base = std::strrchr(file, '/');
  throw Error(std::string(call) + " failed with " + vk_result_name(result) + " (" +
              (base ? base + 1 : file) + ":" + std::to_string(line) + ")");
}

}  // namespace halogen::render
