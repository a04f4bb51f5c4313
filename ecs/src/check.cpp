// Failure path of HALOGEN_ECS_CHECK; see check.h for the debug/release policy.
#include "halogen/ecs/check.h"

#include <cstdio>
#include <cstdlib>

namespace halogen::ecs::detail {

void check_failed(const char* file, int line, const std::string& message) {
#ifdef NDEBUG
  throw Error(message + " (" + file + ":" + std::to_string(line) + ")");
#else
  std::fprintf(stderr, "halogen::ecs check failed at %s:%d: %s\n", file, line, message.c_str());
  std::fflush(stderr);
  std::abort();
#endif
}

}  // namespace halogen::ecs::detail
