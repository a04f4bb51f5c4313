// The decal system: ages every DecalComponent by the tick, destroys the ones whose lifetime ran
// out (0 lives forever), and keeps at most `max_live` decals alive by recycling the oldest
// first (largest age; ties by entity id, so the choice is deterministic). The decal pass
// (issue 7) draws what survives.
#pragma once

#include <cstdint>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"

namespace halogen::gameplay {

struct DecalSettings {
  uint32_t max_live = 512;  // the cap on live decals
};

// Registers the system ("decals", writes DecalComponent; destroys through its command buffer).
void add_decal_system(ecs::Scheduler& scheduler, float tick_seconds, DecalSettings settings = {});

// The system's body on a registry (tests, tools): destroys at once. Returns how many it removed.
uint32_t update_decals(ecs::Registry& registry, float dt, DecalSettings settings = {});

}  // namespace halogen::gameplay
