// StateHash: the sandbox's simulation state as numbers a replay records every tick and a later
// run compares (docs/REPLAYS.md). One XXH3-64 per part (a component type, the player, the set of
// live entities), each over its components field by field (never raw struct bytes: padding is
// not state) in a canonical order (by entity index, then generation), and a total over the
// parts. Floats are hashed as their bits: a replay is either bit-identical or it diverged.
//
// What is not hashed: derived render data the simulation never reads back (skinned vertices are,
// through the pose; draw trees and names are static), the Lua states themselves (a script's
// effect on the world is in the components it writes) and the event queue (its effects are too).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/player.h"

namespace halogen::sandbox {

enum class StatePart : uint8_t {
  entities,         // which entity ids are alive
  player,           // the PlayerController's state
  transform,        // gameplay::Transform
  world_transform,  // gameplay::WorldTransform (matrices and the tick of the last move)
  light,            // gameplay::LightComponent
  sun,              // gameplay::SunComponent
  decal,            // gameplay::DecalComponent
  path_follower,    // gameplay::PathFollower
  animator,         // gameplay::Animator
  skinned_pose,     // gameplay::SkinnedMesh: the joint palette and the skinned positions
  mesh_renderer,    // gameplay::MeshRenderer
  script,           // scripts::ScriptComponent (path and params)
  particles,        // gameplay::ParticleEmitterComponent: settings, state and every live particle
  parent,           // gameplay::Parent: the transform hierarchy's links
  count
};
constexpr std::size_t kStatePartCount = static_cast<std::size_t>(StatePart::count);
const char* state_part_name(StatePart part);

struct StateHash {
  uint64_t total = 0;  // XXH3-64 over the parts' full 64-bit hashes
  // The parts' hashes, truncated to 32 bits as a replay stores them: they only say which parts
  // differ once the total has (a collision there would only shorten the list).
  std::array<uint32_t, kStatePartCount> parts{};
  bool operator==(const StateHash&) const = default;
};

StateHash hash_state(const ecs::Registry& registry, const gameplay::PlayerState& player);

// The names of the parts whose hashes differ between a and b, in StatePart order.
std::vector<std::string> differing_parts(const StateHash& a, const StateHash& b);

}  // namespace halogen::sandbox
