// The inside of ScriptHost: one Script per instance (its lua_State, budget and memory
// accounting, timers, random source, file stamp) and the host State that the Lua bindings
// (lua_api.cpp) reach through the running script. Private to scripts/src.
#pragma once

#include <chrono>
#include <compare>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/events.h"
#include "halogen/gameplay/particles.h"
#include "halogen/scripts/script_host.h"
#include "halogen/scripts/random.h"
#include "watchdog.h"

struct lua_State;

namespace halogen::scripts {

struct Script;

// What one lua_State's allocator hands out, and where the script was when it said no.
struct Memory {
  std::size_t used = 0;
  std::size_t limit = 0;
  bool refused = false;     // a request was refused: sticky until the state is closed
  lua_State* L = nullptr;   // set once lua_newstate returned
  int where_line = 0;       // innermost Lua line at the first refusal
  std::string where;        // "path:line" at the first refusal
  std::string traceback;    // built without allocating from the capped state
  // The last refused request: Lua retries it once after an emergency collection.
  const void* refused_ptr = nullptr;
  std::size_t refused_osize = 0;
  std::size_t refused_nsize = 0;
};

struct Timer {
  std::uint32_t id = 0;
  double due = 0.0;     // simulation time
  double period = 0.0;  // 0: after(), fires once
  int fn = 0;           // registry reference to the callback
};

// Stable run order: level scripts (by id) before entity scripts (by entity).
struct ScriptKey {
  std::uint32_t kind = 0;  // 0 level, 1 entity
  std::uint32_t level_id = 0;
  ecs::Entity entity = ecs::null_entity;
  friend auto operator<=>(const ScriptKey&, const ScriptKey&) = default;
};

struct FileStamp {
  bool exists = false;
  std::int64_t mtime_ns = 0;
  std::int64_t size = 0;
  friend bool operator==(const FileStamp&, const FileStamp&) = default;
};

struct Script {
  ScriptHost::State* host = nullptr;
  std::string path;
  std::map<std::string, std::string> params;
  ecs::Entity entity = ecs::null_entity;  // null: level script
  std::uint64_t seed = 0;

  lua_State* L = nullptr;  // null while disabled
  Memory memory;
  std::uint64_t budget = 0;
  std::uint64_t budget_step = 0;  // instructions between two count-hook calls of the main thread
  std::uint64_t instructions = 0;  // charged in the current hook call, all threads together
  bool over_budget = false;
  // The wall-clock deadline of the current call (ScriptConfig::call_deadline); sticky like
  // over_budget once passed.
  bool has_deadline = false;
  std::chrono::steady_clock::time_point deadline{};
  bool over_deadline = false;
  Rng rng;
  std::vector<Timer> timers;
  std::uint32_t next_timer = 1;

  bool enabled = false;
  bool needs_load = true;  // loaded at the next tick (new, or its ScriptComponent changed)
  std::uint32_t loads = 0;
  FileStamp stamp;

  std::uint64_t seen_tick = 0;  // entity scripts: last tick its ScriptComponent was seen

  // Filled by the message handler while the failing stack is still there.
  int error_line = 0;
};

// A halogen.spawn of this tick: a reserved entity whose components are recorded at the end of
// the system, and until then live here, so the script can read and write them at once.
struct Spawned {
  ecs::Entity entity = ecs::null_entity;
  gameplay::Transform transform;
  std::optional<gameplay::NameComponent> name;
  std::optional<gameplay::LightComponent> light;
  std::optional<gameplay::DecalComponent> decal;
  std::optional<gameplay::ParticleEmitterComponent> emitter;
  bool destroyed = false;
};

struct ScriptHost::State {
  State(gameplay::EventQueue& e, ScriptConfig c) : config(std::move(c)), events(e) {}

  ScriptConfig config;
  gameplay::EventQueue& events;
  Watchdog watchdog;  // one thread per host: the deadline of the call in flight
  std::map<ScriptKey, std::unique_ptr<Script>> scripts;
  std::vector<ScriptError> errors;
  std::uint32_t next_level_id = 0;
  double step = 1.0 / 60.0;
  double time = 0.0;
  double time_base = 0.0;        // time at tick_base, where the step last changed
  std::uint64_t tick_base = 0;
  std::uint64_t tick = 0;

  // Valid during run() only.
  ecs::SystemContext* ctx = nullptr;
  std::vector<ecs::Entity> reserve;
  std::size_t reserve_used = 0;
  std::vector<Spawned> spawned;
  std::vector<ecs::Entity> destroyed;
  // halogen.attach and detach of this tick, in order (child, parent; null: detached): what the
  // scripts see until the Parent components arrive at the end of the system.
  std::vector<std::pair<ecs::Entity, ecs::Entity>> relinked;

  // --- what the bindings use (script_host.cpp) ------------------------------------------------
  // Valid, and not destroyed by a script this tick.
  bool alive(ecs::Entity e) const;
  Spawned* spawned_this_tick(ecs::Entity e);
  const gameplay::Transform* transform(ecs::Entity e);
  gameplay::Transform* write_transform(ecs::Entity e);
  const gameplay::LightComponent* light(ecs::Entity e);
  gameplay::LightComponent* write_light(ecs::Entity e);
  const gameplay::DecalComponent* decal(ecs::Entity e);
  gameplay::DecalComponent* write_decal(ecs::Entity e);
  const gameplay::ParticleEmitterComponent* emitter(ecs::Entity e);
  gameplay::ParticleEmitterComponent* write_emitter(ecs::Entity e);
  // The emitters scripts spawned that are alive (this tick's too), and the sum of their
  // max_particles: what ScriptConfig's emitter caps are checked against.
  void script_emitters(std::uint32_t& count, std::uint64_t& max_particles);
  // The level's post-processing: its first enabled PostProcessComponent (null if none).
  const gameplay::PostProcessComponent* post();
  gameplay::PostProcessComponent* write_post();
  const gameplay::NameComponent* name(ecs::Entity e);
  // First entity with that name (registry packed order, then this tick's spawns); null if none.
  ecs::Entity find(std::string_view name);
  // Every entity with that name, in the same order, into `found`.
  void find_all(std::string_view name);
  std::vector<ecs::Entity> found;
  // A reserved entity with a Transform; null when the reserve of this tick is used up.
  ecs::Entity spawn(const gameplay::Transform& t);
  // Spawned by a script (this tick or before) or marked ScriptDestroyable by the level.
  bool destroyable(ecs::Entity e);
  void destroy(ecs::Entity e);
  void log(const Script& s, std::string_view line) const;
};

}  // namespace halogen::scripts
