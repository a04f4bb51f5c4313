// Contract checks of the ECS. Every misuse the ECS can detect (dead or stale entity, missing
// component, undeclared access, double ownership) goes through HALOGEN_ECS_CHECK so that it is
// reported where it happens instead of corrupting storage later.
//
// Policy, decided when the ecs library itself is compiled:
//   - debug (NDEBUG not defined): print file:line and the message to stderr, then abort, so a
//     debugger stops at the bug;
//   - release (NDEBUG defined): throw halogen::ecs::Error, so tools and the game loop can log
//     and drop the offending frame instead of crashing a shipped build.
// Non-throwing alternatives exist wherever a failure is expected (try_get, try_write, has).
#pragma once

#include <stdexcept>
#include <string>

namespace halogen::ecs {

class Error : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void check_failed(const char* file, int line, const std::string& message);
}  // namespace detail

}  // namespace halogen::ecs

// The message expression is evaluated only on failure, so it may build strings freely. It is
// built in a separate cold function so that the string code does not bloat the hot caller's
// prologue (measurably slower destroy() otherwise).
#define HALOGEN_ECS_CHECK(condition, message)                                      \
  do {                                                                              \
    if (!(condition)) [[unlikely]] {                                                \
      [&]() __attribute__((noinline, cold)) {                                      \
        ::halogen::ecs::detail::check_failed(__FILE__, __LINE__, (message));       \
      }();                                                                          \
    }                                                                               \
  } while (false)
