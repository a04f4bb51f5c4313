// ScriptHost: runs the level's Lua scripts as one ECS system. Each script instance (one per
// entity with a ScriptComponent, plus the level scripts) owns a sandboxed lua_State with its own
// instruction budget, memory cap and deterministic random source; a script that fails is
// disabled alone and reported through errors() and stderr, and the tick goes on.
// The game loop creates one host per level, registers it with add_script_system() and calls
// set_step() when its simulation step changes. API, sandbox and hot reload: docs/scripts.md.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "halogen/ecs/access.h"
#include "halogen/ecs/entity.h"
#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/events.h"
#include "halogen/scripts/script_component.h"

namespace halogen::scripts {

struct ScriptConfig {
  // Mixed with each script's path and entity into its random seed.
  std::uint64_t level_seed = 0;
  // Lua VM instructions one hook call (chunk, on_spawn, on_update, one on_event, one timer
  // callback) may run, all its threads together: the main thread counted in steps of
  // min(1000, budget) after they run, coroutines in steps paid before they run (16 at each
  // resume, then doubling; docs/scripts.md, "Instruction budget").
  std::uint64_t instruction_budget = 1'000'000;
  // Count every instruction (the count hook fires on each one) instead of in steps: the budget
  // then holds to the instruction and ScriptStatus::instructions is exact. Several times slower;
  // for tests and measurements (tests/scripts/limits_test.cpp calibrates scripts with it).
  bool count_every_instruction = false;
  // Bytes one script's lua_State may hold (everything its allocator hands out).
  std::size_t memory_limit = std::size_t{8} << 20;
  // Wall-clock time one hook call may take, C functions and garbage collection included
  // (docs/scripts.md, "Deadline"); 0: none. Enforced by the count hook and by a watchdog
  // thread. A deadline error is not deterministic by nature: well-behaved scripts take
  // microseconds, so it only stops what is already broken.
  std::chrono::milliseconds call_deadline{100};
  // Ticks between two checks of the script files' modification times; 0: never reload.
  std::uint32_t reload_check_interval = 30;
  // Entities kept ready for halogen.spawn: the most one tick can spawn, all scripts together.
  std::uint32_t spawn_reserve = 128;
  // The folder relative script paths are read from ("": the working directory). Paths stay as
  // given everywhere else (errors, logs, random seeds), so a level's scripts seed the same in
  // every checkout.
  std::string root;
  // The decal kinds of the level's set: halogen.spawn_decal with material >= this is the
  // script's error (the renderer never sees a kind it lacks).
  std::uint32_t decal_kinds = UINT32_MAX;
  // halogen.spawn_emitter's caps (docs/scripts.md "Particles"): emitters scripts spawned alive
  // at once, one emitter's max_particles, and the sum of max_particles over those emitters.
  // Past any of them the call is the script's error; the level's emitters do not count.
  std::uint32_t max_emitters = 64;
  std::uint32_t max_emitter_particles = 5000;
  std::uint64_t max_script_particles = 20000;
  // Where halogen.log and print go, one line each, prefixed "[script path] "; empty: stderr.
  std::function<void(std::string_view)> log;
};

enum class ErrorKind : std::uint8_t {
  file,     // the script file could not be read
  syntax,   // it does not compile
  runtime,  // a Lua error (including calls to missing API functions and stale entities)
  budget,   // the instruction budget of one hook call ran out
  memory,   // the state's memory cap was reached
  deadline, // the call ran past ScriptConfig::call_deadline (wall clock)
};
const char* to_string(ErrorKind kind);

struct ScriptError {
  std::string script;                     // the path, as given
  ecs::Entity entity = ecs::null_entity;  // null for level scripts
  std::string hook;  // "load" (file, compile, chunk), "on_spawn", "on_update", "on_event", "timer"
  ErrorKind kind = ErrorKind::runtime;
  int line = 0;         // innermost line of the script's code involved; 0 when unknown
  std::string message;  // Lua's message, "path:line: ..." when Lua knows the place
  std::string traceback;  // luaL_traceback at the point of the error (empty for syntax/file)
  std::uint64_t tick = 0;
};

struct ScriptStatus {
  std::string path;
  ecs::Entity entity = ecs::null_entity;
  bool enabled = false;
  std::uint32_t loads = 0;  // successful loads (first load and reloads)
  // Lua VM instructions the script's last hook call ran, as the budget counted them: in whole
  // steps of min(1000, budget) (so up to one step short), plus what coroutines paid ahead (a
  // resume that runs r pays up to 2r + 16); exact with count_every_instruction but for one per
  // resume.
  std::uint64_t instructions = 0;
  // Bytes its lua_State holds now, as the memory cap counts them (0 while disabled).
  std::size_t memory_used = 0;
};

class ScriptHost {
 public:
  // Creates the spawn reserve in `registry` directly, so it must not be called during a frame.
  // The host serves that registry only; `events` is read (current()) and raised into during
  // the script system, so no other system may touch it concurrently.
  ScriptHost(ecs::Registry& registry, gameplay::EventQueue& events, ScriptConfig config = {});
  ~ScriptHost();
  ScriptHost(const ScriptHost&) = delete;
  ScriptHost& operator=(const ScriptHost&) = delete;

  // A script bound to no entity (self is nil), loaded at the next tick. Returns its id.
  std::uint32_t add_level_script(std::string path, std::map<std::string, std::string> params = {});

  // The simulation time one tick advances (seconds, default 1/60): on_update's dt and the
  // timers' clock. Never the wall clock.
  void set_step(double seconds);

  // The declared access of the script system: writes Transform and LightComponent; reads
  // DecalComponent, NameComponent, ScriptComponent, SpawnReserve. Spawns and destroys are
  // recorded in its command buffer.
  static ecs::Access access();
  // The system body: one tick of every script. Called by the system add_script_system adds.
  void run(ecs::SystemContext& ctx);

  std::span<const ScriptError> errors() const;
  void clear_errors();
  // In run order: level scripts by id, then entity scripts by entity.
  std::vector<ScriptStatus> scripts() const;
  // Whether the entity's script is loaded and running (false if it has none).
  bool enabled(ecs::Entity entity) const;
  bool level_script_enabled(std::uint32_t id) const;
  // Simulation time at the end of the last tick, and ticks run.
  double time() const;
  std::uint64_t ticks() const;

  struct State;  // the implementation (script_state.h), shared with the Lua bindings

 private:
  std::unique_ptr<State> state_;
};

// Registers the script system ("scripts", ScriptHost::access()) with `scheduler`. The host must
// outlive the scheduler's frames.
void add_script_system(ecs::Scheduler& scheduler, ScriptHost& host);

}  // namespace halogen::scripts
