// update_world_transforms: the ECS system that derives WorldTransform from Transform. It only
// rewrites the entities whose Transform changed this frame (changed<Transform>), so static
// geometry keeps its WorldTransform untouched and extraction can tell what moved; every
// frame it also copies world into prev_world for entities that moved last frame.
#pragma once

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"

namespace halogen::gameplay {

// Registers the system (reads Transform, writes WorldTransform) with `scheduler`.
void add_transform_system(ecs::Scheduler& scheduler);

// The system's body, callable directly (tests, tools).
void update_world_transforms(ecs::Registry& registry);

}  // namespace halogen::gameplay
