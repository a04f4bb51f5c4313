// Change-detection filters for views: `registry.view<const Transform>(changed<Transform>)`
// visits only entities whose Transform was written (write<T>, a mutable view or group, emplace)
// in the current frame, i.e. since the last Registry::advance_frame(). Render extraction uses it
// to skip what did not move.
#pragma once

#include <cstdint>

namespace halogen::ecs {

template <class T>
struct Changed {
  static constexpr std::uint32_t kThisFrame = ~0u;
  // Registry tick after which a write counts; kThisFrame means "this frame only".
  std::uint32_t after = kThisFrame;
};

template <class T>
inline constexpr Changed<T> changed{};

// For consumers that do not run every frame: written in any frame after `tick`
// (a value previously read from Registry::tick()).
template <class T>
constexpr Changed<T> changed_since(std::uint32_t tick) noexcept {
  return Changed<T>{tick};
}

}  // namespace halogen::ecs
