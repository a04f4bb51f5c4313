// The particle emitters from Lua (docs/scripts.md "Particles"): halogen.spawn_emitter{...},
// set_emitter(e, {...}), start_emitter(e), stop_emitter(e) and get_emitter(e). The settings are
// gameplay's by name (gameplay::set_emitter_field, a "preset" first), checked whole by
// gameplay::validate_emitter and against ScriptConfig's caps; anything wrong is the script's
// error naming the field, and the emitter keeps what it had. Installed into the `halogen` table
// by install_api (lua_api.cpp). As there, nothing with a destructor lives across a call that can
// raise a Lua error: a table is read into plain values first (Fields), and the C++ that checks
// them runs inside a try whose message is copied out before luaL_error.
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>

#include <lua.hpp>

#include "halogen/gameplay/particles.h"
#include "halogen/scripts/script_component.h"
#include "lua_api.h"
#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

// A settings table, read out of Lua. The strings point into the table's keys and values, which
// live while the table is on the stack.
struct Fields {
  struct Field {
    const char* key;
    double values[4];
    int count;
    const char* text;  // a name, or "true"/"false"; null for numbers
  };
  Field fields[32];
  int count = 0;
  bool has_position = false;
  glm::dvec3 position{0.0};
  int emitting = -1;  // -1: not given
  const char* preset = nullptr;
  const char* name = nullptr;
  size_t name_len = 0;
};

void read_fields(lua_State* L, int index, const char* fn, bool spawning, Fields& f) {
  luaL_checktype(L, index, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    const char* key = field_key(L, fn);
    const int type = lua_type(L, -1);
    if (is_field(key, "position")) {
      f.position = check_position(L, -1, fn, f.position);
      f.has_position = true;
    } else if (is_field(key, "emitting")) {
      if (type != LUA_TBOOLEAN) luaL_error(L, "halogen.%s: emitting must be true or false", fn);
      f.emitting = lua_toboolean(L, -1);
    } else if (spawning && (is_field(key, "preset") || is_field(key, "name"))) {
      if (type != LUA_TSTRING) luaL_error(L, "halogen.%s: %s must be a string", fn, key);
      if (is_field(key, "preset"))
        f.preset = lua_tostring(L, -1);
      else
        f.name = lua_tolstring(L, -1, &f.name_len);
    } else {
      if (f.count == 32) luaL_error(L, "halogen.%s: more than 32 fields", fn);
      Fields::Field& out = f.fields[f.count++];
      out.key = key;
      out.count = 0;
      out.text = nullptr;
      if (type == LUA_TNUMBER) {
        out.values[out.count++] = lua_tonumber(L, -1);
      } else if (type == LUA_TSTRING) {
        out.text = lua_tostring(L, -1);
      } else if (type == LUA_TBOOLEAN) {
        out.text = lua_toboolean(L, -1) ? "true" : "false";
      } else if (type == LUA_TTABLE) {  // {a, b, c[, d]}, or {x=, y=, z=}, or {r=, g=, b=, a=}
        static const char* const xyzw[] = {"x", "y", "z", "w"};
        static const char* const rgba[] = {"r", "g", "b", "a"};
        const lua_Unsigned n = lua_rawlen(L, -1);
        if (n > 4) luaL_error(L, "halogen.%s: %s has %d numbers (at most 4)", fn, key, int(n));
        for (int i = 0; i < 4; ++i) {
          int t = n > 0 ? lua_geti(L, -1, i + 1) : lua_getfield(L, -1, xyzw[i]);
          if (n == 0 && t == LUA_TNIL) {
            lua_pop(L, 1);
            t = lua_getfield(L, -1, rgba[i]);
          }
          if (t == LUA_TNIL) {
            lua_pop(L, 1);
            break;
          }
          if (t != LUA_TNUMBER) luaL_error(L, "halogen.%s: %s must hold numbers", fn, key);
          out.values[out.count++] = lua_tonumber(L, -1);
          lua_pop(L, 1);
        }
      } else {
        luaL_error(L, "halogen.%s: %s must be a number, a table of numbers, a name or a boolean (got %s)", fn, key,
                   luaL_typename(L, -1));
      }
    }
    lua_pop(L, 1);
  }
}

// `f` over `s` (a preset first, when given), checked whole and against the scripts' caps;
// false with the message in `error` when anything is wrong (`s` is then half-applied: the
// caller's copy).
bool apply_fields(const Fields& f, const char* fn, const ScriptConfig& config, gameplay::ParticleEmitterSettings& s,
                  char* error, std::size_t error_size) noexcept {
  try {
    const std::string where = std::string("halogen.") + fn;
    if (f.preset) s = gameplay::emitter_preset(f.preset, where);
    for (int i = 0; i < f.count; ++i) {
      const Fields::Field& field = f.fields[i];
      if (gameplay::emitter_field_is_text(field.key) != (field.text != nullptr))
        throw std::invalid_argument(where + ": " + field.key +
                                    (field.text ? ": expected a number or numbers" : ": expected a name or a boolean"));
      gameplay::set_emitter_field(s, field.key, std::span<const double>(field.values, std::size_t(field.count)),
                                  field.text ? field.text : "", where);
    }
    gameplay::validate_emitter(s, where);
    if (s.max_particles > config.max_emitter_particles)
      throw std::invalid_argument(where + ": max_particles is " + std::to_string(s.max_particles) +
                                  ", above the scripts' cap of " + std::to_string(config.max_emitter_particles) +
                                  " per emitter (ScriptConfig::max_emitter_particles)");
    return true;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return false;
  }
}

// spawn_emitter{preset=, position=, emitting=, name=, <any particle setting>}: an entity with
// Transform (at position) and ParticleEmitterComponent, which the script may move, change, stop
// and destroy. Its particles are gameplay's.
int l_spawn_emitter(lua_State* L) {
  const char* fn = "spawn_emitter";
  Fields f;
  read_fields(L, 1, fn, true, f);
  ScriptHost::State& host = host_of(L);
  gameplay::ParticleEmitterSettings s;
  char error[320];
  if (!apply_fields(f, fn, host.config, s, error, sizeof error)) return luaL_error(L, "%s", error);
  std::uint32_t alive = 0;
  std::uint64_t reserved = 0;
  host.script_emitters(alive, reserved);
  if (alive >= host.config.max_emitters)
    return luaL_error(L, "halogen.spawn_emitter: %d emitters spawned by scripts are alive, the cap "
                         "(ScriptConfig::max_emitters)", int(alive));
  if (reserved + s.max_particles > host.config.max_script_particles)
    return luaL_error(L, "halogen.spawn_emitter: %d more particles would make %d for the scripts' emitters, above their "
                         "cap of %d (ScriptConfig::max_script_particles)",
                      int(s.max_particles), int(reserved + s.max_particles), int(host.config.max_script_particles));
  gameplay::Transform t;
  t.position = f.position;
  const ecs::Entity e = host.spawn(t);
  if (is_null(e))
    return luaL_error(L, "halogen.spawn_emitter: more than %d spawns in one tick (ScriptConfig::spawn_reserve)",
                      static_cast<int>(host.config.spawn_reserve));
  Spawned& sp = *host.spawned_this_tick(e);
  sp.emitter.emplace();
  sp.emitter->settings = s;
  sp.emitter->emitting = f.emitting != 0;
  if (f.name != nullptr) sp.name = gameplay::NameComponent{std::string(f.name, f.name_len)};
  push_entity(L, e);
  return 1;
}

gameplay::ParticleEmitterComponent* writable_emitter(lua_State* L, int arg, const char* fn) {
  const ecs::Entity e = check_entity(L, arg, fn);
  gameplay::ParticleEmitterComponent* p = host_of(L).write_emitter(e);
  if (p == nullptr) luaL_error(L, "halogen.%s: %s has no particle emitter", fn, describe(e).text);
  return p;
}

// set_emitter(e, {position=, emitting=, <any particle setting>}): applied whole or not at all;
// the live particles go on under the new settings.
int l_set_emitter(lua_State* L) {
  const char* fn = "set_emitter";
  const ecs::Entity e = check_entity(L, 1, fn);
  ScriptHost::State& host = host_of(L);
  if (host.emitter(e) == nullptr) return luaL_error(L, "halogen.set_emitter: %s has no particle emitter", describe(e).text);
  Fields f;
  read_fields(L, 2, fn, false, f);
  gameplay::ParticleEmitterSettings s = host.emitter(e)->settings;
  char error[320];
  if (!apply_fields(f, fn, host.config, s, error, sizeof error)) return luaL_error(L, "%s", error);
  if (f.has_position) host.write_transform(e)->position = f.position;
  gameplay::ParticleEmitterComponent& p = *host.write_emitter(e);
  p.settings = s;
  if (f.emitting >= 0) p.emitting = f.emitting != 0;
  return 0;
}

// start_emitter(e): emitting again, its burst included; stop_emitter(e): no new particles (the
// live ones run out).
int l_start_emitter(lua_State* L) {
  gameplay::ParticleEmitterComponent& p = *writable_emitter(L, 1, "start_emitter");
  p.emitting = true;
  p.started = false;
  return 0;
}
int l_stop_emitter(lua_State* L) {
  writable_emitter(L, 1, "stop_emitter")->emitting = false;
  return 0;
}

// get_emitter(e): {emitting=, live=, emitted=, dropped=, rate=, max_particles=}.
int l_get_emitter(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "get_emitter");
  const gameplay::ParticleEmitterComponent* p = host_of(L).emitter(e);
  if (p == nullptr) return luaL_error(L, "halogen.get_emitter: %s has no particle emitter", describe(e).text);
  lua_createtable(L, 0, 6);
  lua_pushboolean(L, p->emitting);
  lua_setfield(L, -2, "emitting");
  lua_pushinteger(L, static_cast<lua_Integer>(p->particles.size()));
  lua_setfield(L, -2, "live");
  lua_pushinteger(L, static_cast<lua_Integer>(p->emitted));
  lua_setfield(L, -2, "emitted");
  lua_pushinteger(L, static_cast<lua_Integer>(p->dropped));
  lua_setfield(L, -2, "dropped");
  lua_pushnumber(L, p->settings.rate);
  lua_setfield(L, -2, "rate");
  lua_pushinteger(L, p->settings.max_particles);
  lua_setfield(L, -2, "max_particles");
  return 1;
}

}  // namespace

void install_particle_api(lua_State* L) {
  const luaL_Reg api[] = {
      {"spawn_emitter", guarded<l_spawn_emitter>}, {"set_emitter", guarded<l_set_emitter>},
      {"start_emitter", guarded<l_start_emitter>}, {"stop_emitter", guarded<l_stop_emitter>},
      {"get_emitter", guarded<l_get_emitter>},     {nullptr, nullptr},
  };
  luaL_setfuncs(L, api, 0);
}

}  // namespace halogen::scripts
