// bake::Error: the one exception type of the bake library (bad input named with its problem,
// Embree failures). Its own type, so a caller tells a bake failure from render_data's render::Error.
#pragma once

#include <stdexcept>
#include <string>

namespace halogen::bake {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace halogen::bake
