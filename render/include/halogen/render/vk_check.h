// Error handling for Vulkan calls. Every failing VkResult becomes a render::Error whose
// message names the call and the result, so a caller can print one clear line and exit.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "halogen/render/error.h"

namespace halogen::render {

const char* vk_result_name(VkResult result);

[[noreturn]] void throw_vk_error(VkResult result, const char* call, const char* file, int line);

inline void vk_check(VkResult result, const char* call, const char* file, int line) {
  if (result < 0) throw_vk_error(result, call, file, line);
}

}  // namespace halogen::render

#define HALOGEN_VK(call) ::halogen::render::vk_check((call), #call, __FILE__, __LINE__)
