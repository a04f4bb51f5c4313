// Autopilots: scripted players that record the sandbox's replays (halogen_replay record). Each
// is a function of the tick and the player's state (it steers towards waypoints), so it is only
// ever run while recording: the replay stores the inputs it produced, and replaying never
// calls it again. docs/REPLAYS.md lists what each one does and where its markers are.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "halogen/gameplay/player.h"
#include "halogen/sandbox/replay.h"

namespace halogen::sandbox {

// One recording's input source: called once per tick, in order, from tick 0.
using AutopilotStep = std::function<gameplay::PlayerInput(uint64_t tick, const gameplay::PlayerState& state)>;

struct Autopilot {
  std::string name;         // "demo", "corridor_walk", "courtyard_fight", "stress"
  std::string description;  // one line
  std::string level = "levels/industrial.json";  // relative to assets/
  uint64_t ticks = 0;
  std::function<AutopilotStep()> start;  // a fresh step function (its own waypoint progress) per recording
  std::vector<ReplayMarker> markers;
};

const std::vector<Autopilot>& autopilots();
const Autopilot* find_autopilot(const std::string& name);

// The demo's inputs for tick `tick` (the walk assets/replays/demo.hreplay holds): from the
// courtyard into the hall and back (looks around, shoots the spray wall, toggles the
// flashlight, uses the light switch).
gameplay::PlayerInput demo_autopilot(uint64_t tick);
constexpr uint64_t kDemoTicks = 60 * 12;

}  // namespace halogen::sandbox
