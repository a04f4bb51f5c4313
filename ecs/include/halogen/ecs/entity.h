// Entity: the id of a game object and nothing else (Filament style). Components live in pools
// owned by a Registry; an Entity only names a slot and the generation of that slot.
// Used by every part of the ECS and by gameplay/, render extraction and scripts.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>

namespace halogen::ecs {

struct Entity {
  // Slot in the registry's entity table; dense from 0, recycled after destroy.
  std::uint32_t index = ~0u;
  // Bumped every time the slot is recycled, so an id kept past destroy() never matches the
  // slot's next occupant. Generation 0 is never handed out (CommandBuffer uses it for
  // placeholders); a slot whose generation reached the limit is retired, never wrapped.
  std::uint32_t generation = ~0u;

  friend constexpr bool operator==(Entity, Entity) = default;
  // Index first, then generation: gives replays and tests a canonical order.
  friend constexpr auto operator<=>(Entity, Entity) = default;
};

inline constexpr Entity null_entity{};

constexpr bool is_null(Entity e) noexcept { return e == null_entity; }

inline std::string to_string(Entity e) {
  if (is_null(e)) return "entity(null)";
  return "entity(" + std::to_string(e.index) + "v" + std::to_string(e.generation) + ")";
}

}  // namespace halogen::ecs

template <>
struct std::hash<halogen::ecs::Entity> {
  std::size_t operator()(halogen::ecs::Entity e) const noexcept {
    return std::hash<std::uint64_t>{}((std::uint64_t{e.generation} << 32) | e.index);
  }
};

// Views compare runs of entity arrays with memcmp.
static_assert(sizeof(halogen::ecs::Entity) == 8 && std::has_unique_object_representations_v<halogen::ecs::Entity>);
