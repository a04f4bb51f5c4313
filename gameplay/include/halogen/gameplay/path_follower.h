// PathFollower: moves an entity along a polyline at a constant speed, facing its direction of
// travel (characters walking a route, lights sweeping a corridor). The entity's Transform is
// the path's frame times `local` (so a multi-part model keeps its parts' placement). Driven by
// the simulation's fixed dt: deterministic.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"

namespace halogen::gameplay {

struct PathFollower {
  std::vector<glm::vec3> points;  // at least 2; world space
  float speed = 1.0f;             // metres per second
  bool loop = true;               // back to the first point; false: ping-pong
  glm::mat4 local{1.0f};          // the entity's placement relative to the path frame
  float distance = 0.0f;          // travelled so far (state)
};

// The path frame at `distance` along `f`'s polyline: position on it, -Z along the travel
// direction (projected on the ground plane), +Y up.
glm::mat4 path_frame(const PathFollower& f, float distance);

// Advances every PathFollower by dt and writes its entity's Transform. Registered as a system
// (reads nothing else, writes PathFollower and Transform).
void add_path_follower_system(ecs::Scheduler& scheduler, float tick_seconds);
void update_path_followers(ecs::Registry& registry, float dt);

}  // namespace halogen::gameplay
