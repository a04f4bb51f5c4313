// See script_host.h. One tick of the script system, in this order:
//   1. time = the tick count x step (from the last step change); the spawn reserve of this tick is read (entities tagged SpawnReserve);
//   2. entity scripts follow their ScriptComponents (new ones queued for loading, changed ones
//      reloaded, those whose entity or component went away closed);
//   3. every reload_check_interval ticks, files whose (mtime, size) changed are queued;
//   4. queued scripts load, in run order: fresh state, chunk, on_spawn;
//   5. every enabled script, in run order: on_event for each of last tick's events, the
//      timers due by now, on_update(dt);
//   6. this tick's spawns get their components, and the reserve is topped up (command buffer).
#include "halogen/scripts/script_host.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include <sys/stat.h>

#include <lua.hpp>

#include "lua_api.h"
#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

using gameplay::DecalComponent;
using gameplay::LightComponent;
using gameplay::NameComponent;
using gameplay::Transform;

// Timers due within this much of now fire now: sums of float steps are not exact.
constexpr double kTimeEpsilon = 1e-9;
// Timer callbacks one script runs in one tick at most (a period far below the step would
// otherwise fire without end); then repeating timers skip ahead.
constexpr int kMaxTimerCallsPerTick = 256;

std::uint64_t seed_of(std::uint64_t level_seed, const std::string& path, ecs::Entity e, std::uint32_t level_id) {
  std::uint64_t x = level_seed;
  std::uint64_t h = splitmix64(x);
  x ^= fnv1a64(path);
  h ^= splitmix64(x);
  x ^= (std::uint64_t{e.generation} << 32) | e.index;
  h ^= splitmix64(x);
  x ^= level_id;
  return h ^ splitmix64(x);
}

// One stat() call: modification time (ns) and size.
FileStamp stamp_of(const std::string& path) {
  FileStamp s;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return s;
  s.exists = true;
  s.mtime_ns = std::int64_t{st.st_mtim.tv_sec} * 1'000'000'000 + st.st_mtim.tv_nsec;
  s.size = st.st_size;
  return s;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = std::move(ss).str();
  return !in.bad();
}

// The file a script path names: relative paths are read from ScriptConfig::root.
std::string file_of(const ScriptHost::State& st, const std::string& path) {
  if (st.config.root.empty() || path.empty() || path.front() == '/') return path;
  return st.config.root + "/" + path;
}

std::string entity_text(ecs::Entity e) { return is_null(e) ? std::string("level") : ecs::to_string(e); }

void report(ScriptHost::State& st, Script& s, const char* hook, const CallResult& r) {
  ScriptError e;
  e.script = s.path;
  e.entity = s.entity;
  e.hook = hook;
  e.kind = r.kind;
  e.line = r.line;
  e.message = r.message;
  e.traceback = r.traceback;
  e.tick = st.tick;
  std::fprintf(stderr, "halogen::scripts: %s error in %s (%s, %s, line %d), script disabled: %s\n%s%s", to_string(e.kind),
               e.script.c_str(), entity_text(e.entity).c_str(), hook, e.line, e.message.c_str(), e.traceback.c_str(),
               e.traceback.empty() ? "" : "\n");
  st.errors.push_back(std::move(e));
}

void disable(Script& s) {
  close_state(s);
  s.enabled = false;
}

// Calls a global hook if the script defines it: the light userdata is a HookCall.
struct HookCall {
  const char* name = nullptr;
  const double* dt = nullptr;
  const gameplay::Event* event = nullptr;
};

int call_hook_body(lua_State* L) {
  const HookCall& call = *static_cast<const HookCall*>(lua_touserdata(L, 1));
  if (lua_getglobal(L, call.name) != LUA_TFUNCTION) return 0;
  int nargs = 0;
  if (call.dt != nullptr) {
    lua_pushnumber(L, *call.dt);
    nargs = 1;
  }
  if (call.event != nullptr) {
    push_event(L, *call.event);
    nargs = 2;
  }
  lua_call(L, nargs, 0);
  return 0;
}

struct TimerCall {
  int fn = 0;
  bool once = false;
};

int timer_body(lua_State* L) {
  const TimerCall& call = *static_cast<const TimerCall*>(lua_touserdata(L, 1));
  lua_rawgeti(L, LUA_REGISTRYINDEX, call.fn);
  if (call.once) luaL_unref(L, LUA_REGISTRYINDEX, call.fn);  // the stack keeps it for the call
  lua_call(L, 0, 0);
  return 0;
}

bool call_hook(ScriptHost::State& st, Script& s, const HookCall& call) {
  const CallResult r = invoke(s, call_hook_body, &call);
  if (r.ok) return true;
  report(st, s, call.name, r);
  disable(s);
  return false;
}

void load(ScriptHost::State& st, Script& s) {
  s.needs_load = false;
  disable(s);
  s.stamp = stamp_of(file_of(*s.host, s.path));
  std::string source;
  if (!read_file(file_of(*s.host, s.path), source)) {
    CallResult r;
    r.ok = false;
    r.kind = ErrorKind::file;
    r.message = "cannot read " + s.path;
    report(st, s, "load", r);
    return;
  }
  CallResult r = open_state(s);
  if (r.ok) r = run_chunk(s, source);
  if (!r.ok) {
    report(st, s, "load", r);
    disable(s);
    return;
  }
  s.enabled = true;
  ++s.loads;
  call_hook(st, s, HookCall{"on_spawn", nullptr, nullptr});
}

// Timers that exist when the pass starts and are due by now, earliest first (ties: created
// first). Timers created by these callbacks wait for the next tick.
bool run_timers(ScriptHost::State& st, Script& s) {
  const std::uint32_t existing = s.next_timer;
  for (int fired = 0; fired < kMaxTimerCallsPerTick; ++fired) {
    std::size_t pick = s.timers.size();
    for (std::size_t i = 0; i < s.timers.size(); ++i) {
      const Timer& t = s.timers[i];
      if (t.id >= existing || t.due > st.time + kTimeEpsilon) continue;
      if (pick == s.timers.size() || t.due < s.timers[pick].due ||
          (t.due == s.timers[pick].due && t.id < s.timers[pick].id))
        pick = i;
    }
    if (pick == s.timers.size()) return true;
    TimerCall call{s.timers[pick].fn, s.timers[pick].period == 0.0};
    if (call.once)
      s.timers.erase(s.timers.begin() + static_cast<std::ptrdiff_t>(pick));
    else
      s.timers[pick].due += s.timers[pick].period;
    const CallResult r = invoke(s, timer_body, &call);
    if (!r.ok) {
      report(st, s, "timer", r);
      disable(s);
      return false;
    }
  }
  // Still behind (a period far below the step): skip ahead rather than stall the tick.
  for (Timer& t : s.timers)
    if (t.due <= st.time + kTimeEpsilon) t.due = st.time + std::max(t.period, st.step);
  return true;
}

bool entity_gone(const ScriptHost::State& st, const Script& s) { return !is_null(s.entity) && !st.alive(s.entity); }

// Step 5 for one script. A script whose entity was destroyed this tick (by itself or by an
// earlier script) stops there: its later hooks would only fail on a stale self.
void run_hooks(ScriptHost::State& st, Script& s) {
  if (!s.enabled || entity_gone(st, s)) return;
  for (const gameplay::Event& e : st.events.current())
    if (!call_hook(st, s, HookCall{"on_event", nullptr, &e}) || entity_gone(st, s)) return;
  if (!run_timers(st, s) || entity_gone(st, s)) return;
  const double dt = st.step;
  call_hook(st, s, HookCall{"on_update", &dt, nullptr});
}

}  // namespace

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::file: return "file";
    case ErrorKind::syntax: return "syntax";
    case ErrorKind::runtime: return "runtime";
    case ErrorKind::budget: return "budget";
    case ErrorKind::memory: return "memory";
    case ErrorKind::deadline: return "deadline";
  }
  return "?";
}

// --- State: what the bindings use ---------------------------------------------------------

bool ScriptHost::State::alive(ecs::Entity e) const {
  return ctx != nullptr && ctx->valid(e) && std::find(destroyed.begin(), destroyed.end(), e) == destroyed.end();
}

Spawned* ScriptHost::State::spawned_this_tick(ecs::Entity e) {
  for (Spawned& sp : spawned)
    if (sp.entity == e) return &sp;
  return nullptr;
}

const Transform* ScriptHost::State::transform(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return &sp->transform;
  return ctx->try_get<Transform>(e);
}
Transform* ScriptHost::State::write_transform(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return &sp->transform;
  return ctx->try_write<Transform>(e);
}
const LightComponent* ScriptHost::State::light(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->light ? &*sp->light : nullptr;
  return ctx->try_get<LightComponent>(e);
}
LightComponent* ScriptHost::State::write_light(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->light ? &*sp->light : nullptr;
  return ctx->try_write<LightComponent>(e);
}
const gameplay::PostProcessComponent* ScriptHost::State::post() {
  const gameplay::PostProcessComponent* found = nullptr;
  ctx->view<const gameplay::PostProcessComponent>().each([&](const gameplay::PostProcessComponent& p) {
    if (p.enabled && !found) found = &p;
  });
  return found;
}
gameplay::PostProcessComponent* ScriptHost::State::write_post() {
  ecs::Entity found = ecs::null_entity;
  ctx->view<const gameplay::PostProcessComponent>().each([&](ecs::Entity e, const gameplay::PostProcessComponent& p) {
    if (p.enabled && is_null(found)) found = e;
  });
  return is_null(found) ? nullptr : ctx->try_write<gameplay::PostProcessComponent>(found);
}
const DecalComponent* ScriptHost::State::decal(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->decal ? &*sp->decal : nullptr;
  return ctx->try_get<DecalComponent>(e);
}
DecalComponent* ScriptHost::State::write_decal(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->decal ? &*sp->decal : nullptr;
  return ctx->try_write<DecalComponent>(e);
}
const gameplay::ParticleEmitterComponent* ScriptHost::State::emitter(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->emitter ? &*sp->emitter : nullptr;
  return ctx->try_get<gameplay::ParticleEmitterComponent>(e);
}
gameplay::ParticleEmitterComponent* ScriptHost::State::write_emitter(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->emitter ? &*sp->emitter : nullptr;
  return ctx->try_write<gameplay::ParticleEmitterComponent>(e);
}
void ScriptHost::State::script_emitters(std::uint32_t& count, std::uint64_t& max_particles) {
  count = 0;
  max_particles = 0;
  ctx->view<const gameplay::ParticleEmitterComponent, const ScriptDestroyable>().each(
      [&](ecs::Entity e, const gameplay::ParticleEmitterComponent& p, const ScriptDestroyable&) {
        if (!alive(e)) return;
        ++count;
        max_particles += p.settings.max_particles;
      });
  for (const Spawned& sp : spawned)
    if (!sp.destroyed && sp.emitter) ++count, max_particles += sp.emitter->settings.max_particles;
}
const NameComponent* ScriptHost::State::name(ecs::Entity e) {
  if (Spawned* sp = spawned_this_tick(e)) return sp->name ? &*sp->name : nullptr;
  return ctx->try_get<NameComponent>(e);
}

void ScriptHost::State::find_all(std::string_view wanted) {
  found.clear();
  ctx->view<const NameComponent>().each([&](ecs::Entity e, const NameComponent& n) {
    if (n.name == wanted && alive(e)) found.push_back(e);
  });
  for (const Spawned& sp : spawned)
    if (!sp.destroyed && sp.name && sp.name->name == wanted) found.push_back(sp.entity);
}

ecs::Entity ScriptHost::State::find(std::string_view wanted) {
  find_all(wanted);
  return found.empty() ? ecs::null_entity : found.front();
}

ecs::Entity ScriptHost::State::spawn(const Transform& t) {
  if (reserve_used == reserve.size()) return ecs::null_entity;
  spawned.reserve(spawned.size() + 1);  // may throw: before the reserve entity is taken
  const ecs::Entity e = reserve[reserve_used++];
  ctx->commands().remove<SpawnReserve>(e);
  Spawned sp;
  sp.entity = e;
  sp.transform = t;
  spawned.push_back(std::move(sp));
  return e;
}

bool ScriptHost::State::destroyable(ecs::Entity e) {
  return spawned_this_tick(e) != nullptr || ctx->try_get<ScriptDestroyable>(e) != nullptr;
}

void ScriptHost::State::destroy(ecs::Entity e) {
  destroyed.push_back(e);
  if (Spawned* sp = spawned_this_tick(e)) sp->destroyed = true;
  ctx->commands().destroy(e);
}

void ScriptHost::State::log(const Script& s, std::string_view line) const {
  std::string text = "[" + s.path + "] ";
  text.append(line);
  if (config.log)
    config.log(text);
  else
    std::fprintf(stderr, "%s\n", text.c_str());
}

// --- ScriptHost -------------------------------------------------------------------------------

ScriptHost::ScriptHost(ecs::Registry& registry, gameplay::EventQueue& events, ScriptConfig config)
    : state_(std::make_unique<State>(events, std::move(config))) {
  for (std::uint32_t i = 0; i < state_->config.spawn_reserve; ++i) registry.emplace<SpawnReserve>(registry.create());
}

ScriptHost::~ScriptHost() {
  for (auto& [key, s] : state_->scripts) close_state(*s);
}

std::uint32_t ScriptHost::add_level_script(std::string path, std::map<std::string, std::string> params) {
  State& st = *state_;
  auto s = std::make_unique<Script>();
  s->host = &st;
  const std::uint32_t id = st.next_level_id++;
  s->seed = seed_of(st.config.level_seed, path, ecs::null_entity, id);
  s->path = std::move(path);
  s->params = std::move(params);
  st.scripts.emplace(ScriptKey{0, id, ecs::null_entity}, std::move(s));
  return id;
}

void ScriptHost::set_step(double seconds) {
  state_->time_base = state_->time;  // the clock goes on from here at the new step
  state_->tick_base = state_->tick;
  state_->step = seconds;
}

ecs::Access ScriptHost::access() {
  return ecs::Access()
      .write<Transform>()
      .write<LightComponent>()
      .write<gameplay::PostProcessComponent>()
      .write<DecalComponent>()
      .write<gameplay::ParticleEmitterComponent>()
      .read<gameplay::Parent>()
      .write<gameplay::ProbeComponent>()
      .read<NameComponent>()
      .read<ScriptComponent>()
      .read<SpawnReserve>()
      .read<ScriptDestroyable>();
}

void ScriptHost::run(ecs::SystemContext& ctx) {
  State& st = *state_;
  // The bindings reach the world only through ctx, and only during this call.
  struct ContextScope {
    State& st;
    ~ContextScope() { st.ctx = nullptr; }
  } scope{st};
  st.ctx = &ctx;
  ++st.tick;
  // The tick count times the step, not a running sum: summing 1/60 drifts 1.4 us in 24 hours,
  // enough to move a timer due on a whole second to the next tick (docs/STABILITY.md "Time").
  st.time = st.time_base + double(st.tick - st.tick_base) * st.step;
  st.reserve.clear();
  st.reserve_used = 0;
  st.spawned.clear();
  st.destroyed.clear();
  st.relinked.clear();
  ctx.view<const SpawnReserve>().each([&](ecs::Entity e, const SpawnReserve&) { st.reserve.push_back(e); });

  // 2. Entity scripts follow their components.
  ctx.view<const ScriptComponent>().each([&](ecs::Entity e, const ScriptComponent& c) {
    auto [it, inserted] = st.scripts.try_emplace(ScriptKey{1, 0, e});
    if (inserted) {
      it->second = std::make_unique<Script>();
      it->second->host = &st;
      it->second->entity = e;
    }
    Script& s = *it->second;
    s.seen_tick = st.tick;
    if (inserted || s.path != c.path || s.params != c.params) {
      s.path = c.path;
      s.params = c.params;
      s.seed = seed_of(st.config.level_seed, s.path, e, 0);
      s.needs_load = true;
    }
  });
  for (auto it = st.scripts.begin(); it != st.scripts.end();) {
    if (it->first.kind == 1 && it->second->seen_tick != st.tick) {
      close_state(*it->second);
      it = st.scripts.erase(it);
    } else {
      ++it;
    }
  }

  // 3. Hot reload: any change of the file, whether the script runs or was disabled by an error.
  const std::uint32_t interval = st.config.reload_check_interval;
  if (interval != 0 && st.tick % interval == 0) {
    std::map<std::string_view, FileStamp> stamps;  // one stat per file, however many instances
    for (auto& [key, s] : st.scripts) {
      auto [it, fresh] = stamps.try_emplace(s->path);
      if (fresh) it->second = stamp_of(file_of(st, s->path));
      if (!s->needs_load && it->second != s->stamp) s->needs_load = true;
    }
  }

  // 4, 5.
  for (auto& [key, s] : st.scripts)
    if (s->needs_load && !entity_gone(st, *s)) load(st, *s);
  for (auto& [key, s] : st.scripts) run_hooks(st, *s);

  // 6. Spawned entities get their components at the end of the frame's stage.
  ecs::CommandBuffer& commands = ctx.commands();
  for (Spawned& sp : st.spawned) {
    if (sp.destroyed) continue;
    const glm::dmat4 world = gameplay::to_matrix(sp.transform);
    commands.emplace<Transform>(sp.entity, sp.transform);
    commands.emplace<gameplay::WorldTransform>(sp.entity, gameplay::WorldTransform{world, world, 0});
    commands.emplace<ScriptDestroyable>(sp.entity);
    if (sp.name) commands.emplace<NameComponent>(sp.entity, std::move(*sp.name));
    if (sp.light) commands.emplace<LightComponent>(sp.entity, *sp.light);
    if (sp.decal) commands.emplace<DecalComponent>(sp.entity, *sp.decal);
    if (sp.emitter) commands.emplace<gameplay::ParticleEmitterComponent>(sp.entity, std::move(*sp.emitter));
  }
  for (std::size_t left = st.reserve.size() - st.reserve_used; left < st.config.spawn_reserve; ++left)
    commands.emplace<SpawnReserve>(commands.create());
  st.spawned.clear();
  st.relinked.clear();
}

std::span<const ScriptError> ScriptHost::errors() const { return state_->errors; }
void ScriptHost::clear_errors() { state_->errors.clear(); }

std::vector<ScriptStatus> ScriptHost::scripts() const {
  std::vector<ScriptStatus> out;
  for (const auto& [key, s] : state_->scripts)
    out.push_back(ScriptStatus{s->path, s->entity, s->enabled, s->loads, s->instructions,
                               s->L != nullptr ? s->memory.used : 0});
  return out;
}

bool ScriptHost::enabled(ecs::Entity entity) const {
  const auto it = state_->scripts.find(ScriptKey{1, 0, entity});
  return it != state_->scripts.end() && it->second->enabled;
}

bool ScriptHost::level_script_enabled(std::uint32_t id) const {
  const auto it = state_->scripts.find(ScriptKey{0, id, ecs::null_entity});
  return it != state_->scripts.end() && it->second->enabled;
}

double ScriptHost::time() const { return state_->time; }
std::uint64_t ScriptHost::ticks() const { return state_->tick; }

void add_script_system(ecs::Scheduler& scheduler, ScriptHost& host) {
  scheduler.add_system("scripts", ScriptHost::access(), [&host](ecs::SystemContext& ctx) { host.run(ctx); });
}

}  // namespace halogen::scripts
