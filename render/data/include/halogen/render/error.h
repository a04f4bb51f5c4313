// render::Error: the one exception type of the render libraries (bad input, missing files,
// missing driver, Vulkan failures). Its message names the input and the problem, so a caller can
// print one clear line and exit. Vulkan failures arrive through vk_check.h.
#pragma once

#include <stdexcept>

namespace halogen::render {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace halogen::render
