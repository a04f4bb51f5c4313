// halogen.probes(), halogen.get_probe(e) and halogen.set_probe(e, {...}) (docs/scripts.md
// "API"): the level's light probes (gameplay::ProbeComponent, baked SH coefficients)
// read and moved from Lua, so a script can follow a probe's light or move a probe with a door.
// Installed into the `halogen` table by install_api (lua_api.cpp). As there, nothing with a
// destructor lives across a call that can raise a Lua error: fields are read into plain values
// first and the component is written only once the whole table has been checked.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <lua.hpp>

#include "halogen/gameplay/components.h"
#include "lua_api.h"
#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

using gameplay::ProbeComponent;

constexpr float kMaxProbeRadius = 1000.0f;  // metres, as the level file's probe_radius

void push_xyz(lua_State* L, double x, double y, double z, bool colour) {
  lua_createtable(L, 0, 3);
  lua_pushnumber(L, x);
  lua_setfield(L, -2, colour ? "r" : "x");
  lua_pushnumber(L, y);
  lua_setfield(L, -2, colour ? "g" : "y");
  lua_pushnumber(L, z);
  lua_setfield(L, -2, colour ? "b" : "z");
}

// A colour {r=, g=, b=} or {a, b, c} at idx into v; a field left out keeps its value;
// non-finite numbers and magnitudes above `limit` are errors naming the field.
void read_rgb(lua_State* L, int idx, double* v, double limit, const char* fn, const char* what) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) luaL_error(L, "halogen.%s: %s must be a table (got %s)", fn, what, luaL_typename(L, idx));
  static const char* const rgb[] = {"r", "g", "b"};
  for (int i = 0; i < 3; ++i) {
    const char* name = rgb[i];
    int type = lua_getfield(L, idx, name);
    if (type == LUA_TNIL) {
      lua_pop(L, 1);
      type = lua_geti(L, idx, i + 1);
    }
    if (type == LUA_TNUMBER) {
      const double x = lua_tonumber(L, -1);
      if (!std::isfinite(static_cast<float>(x))) luaL_error(L, "halogen.%s: %s.%s is not a finite number (%f)", fn, what, name, x);
      if (std::abs(x) > limit) luaL_error(L, "halogen.%s: %s.%s is out of range (%f; the limit is %f)", fn, what, name, x, limit);
      v[i] = x;
    } else if (type != LUA_TNIL) {
      luaL_error(L, "halogen.%s: %s.%s must be a number (got %s)", fn, what, name, luaL_typename(L, -1));
    }
    lua_pop(L, 1);
  }
}

// halogen.probes(): every probe entity, in entity order.
int l_probes(lua_State* L) {
  ScriptHost::State& host = host_of(L);
  host.found.clear();
  host.ctx->view<const ProbeComponent>().each([&](ecs::Entity e, const ProbeComponent&) {
    if (host.alive(e)) host.found.push_back(e);
  });
  std::sort(host.found.begin(), host.found.end());
  lua_createtable(L, static_cast<int>(host.found.size()), 0);
  for (std::size_t i = 0; i < host.found.size(); ++i) {
    push_entity(L, host.found[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

// halogen.get_probe(e): {position={x,y,z}, radius=, baked=, sh={{r,g,b} x 9}}.
int l_get_probe(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "get_probe");
  const ProbeComponent* p = host_of(L).ctx->try_get<ProbeComponent>(e);
  if (p == nullptr) return luaL_error(L, "halogen.get_probe: %s has no probe", describe(e).text);
  lua_createtable(L, 0, 4);
  push_xyz(L, p->position.x, p->position.y, p->position.z, false);
  lua_setfield(L, -2, "position");
  lua_pushnumber(L, p->radius);
  lua_setfield(L, -2, "radius");
  lua_pushboolean(L, p->baked);
  lua_setfield(L, -2, "baked");
  lua_createtable(L, static_cast<int>(p->sh.size()), 0);
  for (std::size_t i = 0; i < p->sh.size(); ++i) {
    push_xyz(L, p->sh[i].r, p->sh[i].g, p->sh[i].b, true);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "sh");
  return 1;
}

// The fields set_probe may change, checked whole before any is applied.
struct ProbeFields {
  glm::dvec3 position;
  float radius;
  std::array<glm::vec3, 9> sh;
  bool sh_set;
};

// halogen.set_probe(e, {position=, radius=, sh=}): moves a probe, changes its reach or gives it
// coefficients (then it counts as baked). Whole or not at all.
int l_set_probe(lua_State* L) {
  const char* fn = "set_probe";
  const ecs::Entity e = check_entity(L, 1, fn);
  ScriptHost::State& host = host_of(L);
  const ProbeComponent* current = host.ctx->try_get<ProbeComponent>(e);
  if (current == nullptr) return luaL_error(L, "halogen.set_probe: %s has no probe", describe(e).text);
  if (!lua_istable(L, 2)) return luaL_error(L, "halogen.set_probe: argument 2 must be a table (got %s)", luaL_typename(L, 2));
  ProbeFields f{current->position, current->radius, current->sh, false};
  lua_pushnil(L);
  while (lua_next(L, 2) != 0) {
    const char* key = field_key(L, fn);
    if (is_field(key, "position")) {
      f.position = check_position(L, -1, fn, f.position);
    } else if (is_field(key, "radius")) {
      if (lua_type(L, -1) != LUA_TNUMBER) return luaL_error(L, "halogen.set_probe: radius must be a number (got %s)", luaL_typename(L, -1));
      const double r = lua_tonumber(L, -1);
      if (!(r > 0.0 && r <= kMaxProbeRadius)) {
        char text[64];  // lua_pushfstring has no %g
        std::snprintf(text, sizeof text, "%g; expected metres in (0, %g]", r, double(kMaxProbeRadius));
        return luaL_error(L, "halogen.set_probe: radius is out of range (%s)", text);
      }
      f.radius = static_cast<float>(r);
    } else if (is_field(key, "sh")) {
      if (!lua_istable(L, -1) || lua_rawlen(L, -1) != 9)
        return luaL_error(L, "halogen.set_probe: sh must be an array of 9 colours {r=, g=, b=}");
      for (int i = 0; i < 9; ++i) {
        lua_rawgeti(L, -1, i + 1);
        double c[3] = {0.0, 0.0, 0.0};
        char what[16];
        std::snprintf(what, sizeof what, "sh[%d]", i + 1);
        read_rgb(L, -1, c, 1e6, fn, what);
        f.sh[std::size_t(i)] = glm::vec3(float(c[0]), float(c[1]), float(c[2]));
        lua_pop(L, 1);
      }
      f.sh_set = true;
    } else {
      return luaL_error(L, "halogen.set_probe: unknown field '%s' (position, radius, sh)", key);
    }
    lua_pop(L, 1);
  }
  ProbeComponent* p = host.ctx->try_write<ProbeComponent>(e);
  p->position = f.position;
  p->radius = f.radius;
  if (f.sh_set) p->sh = f.sh, p->baked = true;
  return 0;
}

}  // namespace

void install_probe_api(lua_State* L) {
  lua_pushcfunction(L, l_probes);
  lua_setfield(L, -2, "probes");
  lua_pushcfunction(L, l_get_probe);
  lua_setfield(L, -2, "get_probe");
  lua_pushcfunction(L, l_set_probe);
  lua_setfield(L, -2, "set_probe");
}

}  // namespace halogen::scripts
