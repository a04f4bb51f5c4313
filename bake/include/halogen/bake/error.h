// bake::Error: the one exception type of the bake library (bad input named with its problem,
// Embree failures). Its own type rather than render::Error so that bake includes no Vulkan header.
#pragma once

#include <stdexcept>
#include <string>

namespace halogen::bake {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace halogen::bake
