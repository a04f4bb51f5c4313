// The `halogen` table a script sees (entities, transforms, lights, decals, timers, events,
// random, log), the `self` and `params` globals, and the conversions between ECS values and
// Lua values that the host also needs (entity handles, event tables). Reference:
// docs/scripts.md, "API".
#pragma once

#include "halogen/ecs/entity.h"
#include "halogen/gameplay/events.h"

struct lua_State;

namespace halogen::scripts {

// Installs halogen.*, self, params and print into the state of script_of(L). Runs inside the
// protected setup call.
void install_api(lua_State* L);

// halogen.get_post and halogen.set_post into the table at the top of the stack (lua_post_api.cpp).
void install_post_api(lua_State* L);

// An entity as a Lua integer: generation in the high 32 bits, index in the low 32 (lossless;
// never 0 for a live entity, since generation 0 is never handed out). Null is nil.
void push_entity(lua_State* L, ecs::Entity e);
ecs::Entity decode_entity(long long handle);

// on_event's arguments: the name, then {entity=, source=, position={x,y,z}, normal={x,y,z},
// value=, text=} (entity/source absent when null).
void push_event(lua_State* L, const gameplay::Event& e);

}  // namespace halogen::scripts
