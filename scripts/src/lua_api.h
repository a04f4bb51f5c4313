// The `halogen` table a script sees (entities, transforms, lights, decals, timers, events,
// random, log), the `self` and `params` globals, and the conversions between ECS values and
// Lua values that the host also needs (entity handles, event tables). Reference:
// docs/scripts.md, "API".
#pragma once

#include <cstdio>
#include <exception>

#include <glm/glm.hpp>
#include <lua.hpp>

#include "halogen/ecs/entity.h"
#include "halogen/gameplay/events.h"
#include "halogen/scripts/script_host.h"

namespace halogen::scripts {

// Installs halogen.*, self, params and print into the state of script_of(L). Runs inside the
// protected setup call.
void install_api(lua_State* L);

// halogen.get_post and halogen.set_post into the table at the top of the stack (lua_post_api.cpp).
void install_post_api(lua_State* L);
// halogen.probes, get_probe and set_probe (lua_probe_api.cpp).
void install_probe_api(lua_State* L);

// halogen.spawn_emitter, set_emitter, start_emitter, stop_emitter, get_emitter into the table
// at the top of the stack (lua_particle_api.cpp).
void install_particle_api(lua_State* L);

// halogen.attach, detach and get_parent into the table at the top of the stack
// (lua_hierarchy_api.cpp).
void install_hierarchy_api(lua_State* L);

// --- what the binding files share (lua_api.cpp) ------------------------------------------------

// The host of the script whose state L is.
ScriptHost::State& host_of(lua_State* L);
struct EntityText {
  char text[40];
};
EntityText describe(ecs::Entity e);  // "entity(3v1)"
// An entity argument that must be alive; a stale or destroyed one is a Lua error naming it.
ecs::Entity check_entity(lua_State* L, int arg, const char* fn);
// A world position {x, y, z} (doubles), at most gameplay::kMaxWorldCoordinate from the origin.
glm::dvec3 check_position(lua_State* L, int idx, const char* fn, glm::dvec3 v);
bool is_field(const char* key, const char* name);
// The string key of the lua_next pair on top (value at -1, key at -2), or an error.
const char* field_key(lua_State* L, const char* fn);
[[noreturn]] void unknown_field(lua_State* L, const char* fn, const char* key);

// A binding with C++ exceptions turned into Lua errors (the message copied out first: nothing
// with a destructor lives when luaL_error jumps).
template <lua_CFunction F>
int guarded(lua_State* L) {
  char what[256];
  try {
    return F(L);
  } catch (const std::exception& e) {
    std::snprintf(what, sizeof what, "%s", e.what());
  } catch (...) {
    std::snprintf(what, sizeof what, "unknown C++ exception");
  }
  return luaL_error(L, "%s", what);
}

// An entity as a Lua integer: generation in the high 32 bits, index in the low 32 (lossless;
// never 0 for a live entity, since generation 0 is never handed out). Null is nil.
void push_entity(lua_State* L, ecs::Entity e);
ecs::Entity decode_entity(long long handle);

// on_event's arguments: the name, then {entity=, source=, position={x,y,z}, normal={x,y,z},
// value=, text=} (entity/source absent when null).
void push_event(lua_State* L, const gameplay::Event& e);

}  // namespace halogen::scripts
