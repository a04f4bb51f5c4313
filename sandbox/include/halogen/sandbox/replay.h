// Replay: a recorded run of the sandbox, the player's input for every simulation tick (the
// simulation is deterministic, so the inputs alone reproduce the run). Binary, little-endian:
//   "HGREPLAY" | u32 version (1) | u32 sizeof(PlayerInput) (24) | u64 level seed |
//   u32 level path length | level path (as the command line gave it) | u64 ticks |
//   ticks x PlayerInput (raw, padding zeroed)
// Loading checks every field and the file's length; a bad file is a render::Error naming it
// and the problem. Issue 8 adds state hashes and frame checks on top.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "halogen/gameplay/player.h"

namespace halogen::sandbox {

struct Replay {
  std::string level;  // the level file it was recorded in
  uint64_t seed = 0;  // that level's seed
  std::vector<gameplay::PlayerInput> inputs;  // one per tick
};

void save_replay(const Replay& replay, const std::string& path);
Replay load_replay(const std::string& path);

// The demo's autopilot: input for tick `tick` of a walk from the courtyard into the hall and
// back (looks around, shoots the spray wall, toggles the flashlight, uses the light switch).
// Used to record assets/replays/demo.hreplay (docs/LEVELS.md); any recorded run replays alike.
gameplay::PlayerInput demo_autopilot(uint64_t tick);
constexpr uint64_t kDemoTicks = 60 * 12;

}  // namespace halogen::sandbox
