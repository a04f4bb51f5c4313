// The components of the scripting layer: ScriptComponent attaches a Lua script to an entity
// (level files and game code emplace it; ScriptHost loads the script the first tick it sees
// it), SpawnReserve marks the empty entities ScriptHost keeps ready for halogen.spawn,
// ScriptDestroyable marks what halogen.destroy may remove.
#pragma once

#include <map>
#include <string>

namespace halogen::scripts {

struct ScriptComponent {
  // The script file, as given: it names the script in errors and logs and seeds its random
  // source, so "lua/alarm.lua" and "./lua/alarm.lua" are two different seeds.
  std::string path;
  // The script's global `params` table (strings; the script converts with tonumber).
  std::map<std::string, std::string> params;
};

// An entity created ahead of time, alive and without components, that halogen.spawn hands out
// during a tick (the ECS has no id reservation, and structural changes inside a system are
// recorded, not applied: docs/scripts.md, "Spawning"). Nothing else should use or remove it.
struct SpawnReserve {};

// An entity scripts may destroy: every entity a script spawned, and those the level marks
// ("destroyable": true in an object's extras). Everything else (the player, the flashlight,
// the weapon, level geometry) belongs to the engine, and halogen.destroy refuses it.
struct ScriptDestroyable {};

}  // namespace halogen::scripts
