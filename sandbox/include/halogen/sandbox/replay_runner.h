// Running replays: the same Game, the same tick() as live play, fed the recorded inputs instead
// of the keyboard; after every tick the state is hashed and compared with the recording. Used
// by halogen_replay (record, check, update), the sandbox's headless run and the tests.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "halogen/sandbox/autopilot.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/replay.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::sandbox {

// Where the replay's level file is: assets/<level>, unless the path is absolute.
std::string replay_level_path(const Replay& replay);
// The replay's level, refused unless it is the one recorded (check_compatible), with the
// replay's seed applied.
Level load_replay_level(const Replay& replay, const std::string& replay_name, float aspect);

struct ReplayRun {
  std::vector<StateHash> hashes;          // after each tick
  std::optional<Divergence> divergence;   // the first tick whose hash differs from the recording
};

// Runs every tick of `replay` on `game` (made from load_replay_level's level, not yet ticked),
// hashing the state after each; `after_tick(t)` runs after tick t (1-based) is hashed, where
// marker frames are drawn. The run goes on past a divergence (so its frames can be looked at).
// Must run inside a job.
ReplayRun run_replay(Game& game, const Replay& replay, const std::function<void(uint64_t tick)>& after_tick = {});

// Records `pilot` on its level: every tick's input and state hash, its markers, the header;
// `on_tick(t, player)` sees the player after tick t (1-based). Must run inside a job on `jobs`.
Replay record_autopilot(const Autopilot& pilot, jobs::JobScheduler& jobs,
                        const std::function<void(uint64_t tick, const gameplay::PlayerState& player)>& on_tick = {},
                        float aspect = 16.0f / 9.0f);

}  // namespace halogen::sandbox
