// ComponentKey: identifies a component type without RTTI. Registry maps keys to pools in
// registration order, Access compares keys to find conflicts between systems.
//
// The key is the address of a per-type inline variable: unique per type within the program,
// costs nothing to obtain, and is only ever compared for equality, never ordered or hashed into
// saved state, so its run-to-run variation cannot leak into iteration order or replays. Anything
// that must be canonical uses the registry's registration order or the type's name instead.
#pragma once

#include <string_view>
#include <type_traits>

namespace halogen::ecs {

using ComponentKey = const void*;

namespace detail {
template <class T>
struct KeyTag {
  static constexpr char id = 0;
};

template <class T>
constexpr std::string_view pretty_name() noexcept {
  // "... [with T = Position; ...]" with g++, "... [T = Position]" with clang.
  constexpr std::string_view f = __PRETTY_FUNCTION__;
  constexpr auto begin = f.find("T = ") + 4;
  constexpr auto end = f.find_first_of(";]", begin);
  return f.substr(begin, end - begin);
}
}  // namespace detail

template <class T>
constexpr ComponentKey component_key() noexcept {
  return &detail::KeyTag<std::remove_cv_t<T>>::id;
}

// Human-readable type name for error messages and frame-graph dumps; stable across runs.
template <class T>
constexpr std::string_view component_name() noexcept {
  return detail::pretty_name<std::remove_cv_t<T>>();
}

}  // namespace halogen::ecs
