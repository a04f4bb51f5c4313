// Replay: a recorded run of the sandbox. The simulation is deterministic, so the player's input
// for every fixed tick reproduces the run; the file also carries what the run must reproduce
// (the state hash of every tick) and where to check it (markers: capture the frame, compare
// the state). The format (version 2, little-endian) is documented in docs/REPLAYS.md:
//   "HGREPLAY" | u32 version | header | inputs | markers | state hashes | u64 XXH3-64 of all
//   bytes before it
// Inputs are delta-coded: a run of ticks equal to the one before costs a mask byte and its
// length, a tick whose look changes 9 bytes. An idle minute is a few bytes; the recorded
// replays take 9 to 27 KB per minute, the per-tick state hashes 202 KB (docs/REPLAYS.md).
//
// Loading checks the checksum first and then every field and length: a truncated, corrupt,
// wrong-version or otherwise bad file is a render::Error naming the file and the problem,
// never a crash. check_compatible() then refuses a replay for another level, another level
// content or other simulation settings, naming the difference.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "halogen/gameplay/player.h"
#include "halogen/sandbox/state_hash.h"

namespace halogen::sandbox {

// What a marker asks for at its tick (bits).
enum ReplayCheck : uint8_t {
  kCheckFrame = 1,  // render the frame at this tick and compare it with its golden
  kCheckState = 2,  // compare the state hash (reported in the check's table)
};

struct ReplayMarker {
  uint64_t tick = 0;   // after this many ticks have run (1 = after the first)
  uint8_t checks = 0;  // ReplayCheck bits
  std::string name;    // [a-z0-9_]+: names the golden (<tick>_<name>.png) and the report row
  bool operator==(const ReplayMarker&) const = default;
};

// A setting the simulation's result depends on, recorded by name.
struct SimulationSetting {
  std::string name;
  double value = 0.0;
  bool operator==(const SimulationSetting&) const = default;
};

struct Replay {
  std::string level;        // the level file, relative to assets/ (or as the command line gave it)
  uint64_t level_hash = 0;  // level_content_hash() of it when recorded
  uint64_t seed = 0;        // the random seed the run used (the level's, unless overridden)
  double tick_seconds = 1.0 / 60.0;
  std::vector<SimulationSetting> settings;  // simulation_settings() when recorded
  std::vector<gameplay::PlayerInput> inputs;  // one per tick
  std::vector<ReplayMarker> markers;          // ascending ticks
  // hashes[t] is the state after tick t + 1; empty when none were recorded, else one per input.
  std::vector<StateHash> hashes;
  // Recoverable oddities found on load, each naming the replay (load_replay logs them): look
  // deltas beyond +-pi radians in one tick, which the player clamps.
  std::vector<std::string> warnings;
};

void save_replay(const Replay& replay, const std::string& path);
// State hashes recorded over other parts than this build's (StatePart) are an error, or, for
// `halogen_replay update` (which records them again), dropped with a warning.
enum class ForeignHashes : uint8_t { refuse, drop };
Replay load_replay(const std::string& path, ForeignHashes foreign = ForeignHashes::refuse);
// The same, from bytes (`name` names them in errors): the fuzz tests use it.
Replay parse_replay(const std::string& bytes, const std::string& name, ForeignHashes foreign = ForeignHashes::refuse);
std::string serialize_replay(const Replay& replay);
// The trailing checksum of a file whose bytes before it are `body` (XXH3-64).
uint64_t replay_checksum(std::string_view body);

// This build's simulation settings: the tick, the player's movement constants, the script
// budgets, the decal cap.
std::vector<SimulationSetting> simulation_settings(double tick_seconds);

// XXH3-64 of what the level is: its file, the scripts it attaches, and its geometry and
// instance placements (what collisions and scripts see), so an edited level is told apart from
// the one a replay was recorded in.
struct Level;
uint64_t level_content_hash(const Level& level);

// Throws render::Error naming `replay_name` and the difference when the replay was recorded in
// another level file, another content of it, or with other simulation settings.
void check_compatible(const Replay& replay, const std::string& replay_name, const std::string& level,
                      uint64_t level_hash, const std::vector<SimulationSetting>& settings);

// The first tick whose state differs from a replay's recorded hash, and which parts differ.
struct Divergence {
  uint64_t tick = 0;  // 1-based, as markers count (the state after this tick)
  uint64_t expected = 0, actual = 0;
  std::vector<std::string> parts;
  std::string describe() const;
};

// The divergence at `tick` (1-based) when `actual` differs from the replay's recorded hash of
// that tick; none when it matches or the replay recorded none for it.
std::optional<Divergence> compare_to_recording(const Replay& replay, uint64_t tick, const StateHash& actual);

}  // namespace halogen::sandbox
