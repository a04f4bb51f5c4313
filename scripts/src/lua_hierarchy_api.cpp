// The transform hierarchy from Lua (docs/scripts.md "Attaching"): halogen.attach(child, parent),
// detach(child) and get_parent(e). attach and detach keep the child where it is in the world:
// its Transform becomes relative to the parent, or the world again. A link that would make a
// loop is the script's error, and so is linking what the script may not destroy (the level's
// own entities unless marked destroyable, the game's: the player's eye, weapon, flashlight). The Parent component arrives with the tick's other structural
// changes (end of the scripts system), before the transforms are composed, so the child follows
// its parent from this tick on. Installed into the `halogen` table by install_api (lua_api.cpp).
#include <lua.hpp>

#include "halogen/gameplay/components.h"
#include "lua_api.h"
#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

// The parent a script sees for `e`: the one it linked this tick, else the component's.
ecs::Entity parent_of(ScriptHost::State& host, ecs::Entity e) {
  for (auto it = host.relinked.rbegin(); it != host.relinked.rend(); ++it)
    if (it->first == e) return it->second;
  const gameplay::Parent* p = host.ctx->try_get<gameplay::Parent>(e);
  return p != nullptr && host.alive(p->entity) ? p->entity : ecs::null_entity;
}

// `e`'s world placement now, through this tick's links: its Transform under its parents'.
glm::dmat4 world_of(ScriptHost::State& host, ecs::Entity e) {
  glm::dmat4 m = gameplay::to_matrix(*host.transform(e));
  for (int depth = 0; depth < 256; ++depth) {
    const ecs::Entity p = parent_of(host, e);
    if (ecs::is_null(p) || host.transform(p) == nullptr) break;
    m = gameplay::to_matrix(*host.transform(p)) * m;
    e = p;
  }
  return m;
}

bool loops(ScriptHost::State& host, ecs::Entity child, ecs::Entity parent) {
  for (int depth = 0; depth < 256 && !ecs::is_null(parent); ++depth) {
    if (parent == child) return true;
    parent = parent_of(host, parent);
  }
  return !ecs::is_null(parent);
}

void relink(ScriptHost::State& host, ecs::Entity child, ecs::Entity parent) {
  const glm::dmat4 world = world_of(host, child);
  const glm::dmat4 base = ecs::is_null(parent) ? glm::dmat4(1.0) : world_of(host, parent);
  *host.write_transform(child) = gameplay::transform_from(glm::inverse(base) * world);
  host.relinked.emplace_back(child, parent);
  if (ecs::is_null(parent))
    host.ctx->commands().remove<gameplay::Parent>(child);
  else
    host.ctx->commands().emplace<gameplay::Parent>(child, gameplay::Parent{parent});
}

int l_attach(lua_State* L) {
  const ecs::Entity child = check_entity(L, 1, "attach");
  const ecs::Entity parent = check_entity(L, 2, "attach");
  ScriptHost::State& host = host_of(L);
  if (!host.destroyable(child))
    return luaL_error(L, "halogen.attach: %s is the level's or the game's (scripts attach only what they spawned)",
                      describe(child).text);
  if (host.transform(child) == nullptr || host.transform(parent) == nullptr)
    return luaL_error(L, "halogen.attach: %s and %s must both have a transform", describe(child).text, describe(parent).text);
  if (loops(host, child, parent))
    return luaL_error(L, "halogen.attach: %s under %s would make a loop", describe(child).text, describe(parent).text);
  relink(host, child, parent);
  return 0;
}

int l_detach(lua_State* L) {
  const ecs::Entity child = check_entity(L, 1, "detach");
  ScriptHost::State& host = host_of(L);
  if (!host.destroyable(child))
    return luaL_error(L, "halogen.detach: %s is the level's or the game's (scripts detach only what they spawned)",
                      describe(child).text);
  if (ecs::is_null(parent_of(host, child))) return 0;
  relink(host, child, ecs::null_entity);
  return 0;
}

int l_get_parent(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "get_parent");
  const ecs::Entity p = parent_of(host_of(L), e);
  if (ecs::is_null(p))
    lua_pushnil(L);
  else
    push_entity(L, p);
  return 1;
}

}  // namespace

void install_hierarchy_api(lua_State* L) {
  const luaL_Reg api[] = {
      {"attach", guarded<l_attach>}, {"detach", guarded<l_detach>}, {"get_parent", guarded<l_get_parent>}, {nullptr, nullptr}};
  luaL_setfuncs(L, api, 0);
}

}  // namespace halogen::scripts
