// See lua_api.h. The bindings are C-style on purpose: a Lua error is a longjmp, so no binding
// keeps an object with a destructor alive across a call that can raise one (arguments are
// read into plain values first, strings are built only in helpers that call no Lua). Every
// binding runs through `guarded`, which turns a C++ exception into a Lua error instead of
// letting it unwind through Lua's C frames.
#include "lua_api.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <lua.hpp>

#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

using gameplay::DecalComponent;
using gameplay::LightComponent;
using gameplay::Transform;
namespace limits = render::limits;

}  // namespace

// The helpers lua_api.h shares with the other binding files.
ScriptHost::State& host_of(lua_State* L) { return *script_of(L).host; }

// --- entities ------------------------------------------------------------------------------

EntityText describe(ecs::Entity e) {
  EntityText t;
  std::snprintf(t.text, sizeof t.text, "entity(%uv%u)", e.index, e.generation);
  return t;
}

// An entity argument that must be alive; a stale or destroyed one is a Lua error naming it.
ecs::Entity check_entity(lua_State* L, int arg, const char* fn) {
  if (!lua_isinteger(L, arg)) {
    luaL_error(L, "halogen.%s: argument %d must be an entity (got %s)", fn, arg, luaL_typename(L, arg));
  }
  const ecs::Entity e = decode_entity(lua_tointeger(L, arg));
  if (!host_of(L).alive(e)) luaL_error(L, "halogen.%s: %s is stale (destroyed, or never existed)", fn, describe(e).text);
  return e;
}


namespace {


// For event fields: any handle, alive or not (an event may be about something now gone).
ecs::Entity opt_entity_field(lua_State* L, int table, const char* field, const char* fn, ecs::Entity fallback) {
  ecs::Entity e = fallback;
  const int type = lua_getfield(L, table, field);
  if (lua_isinteger(L, -1))
    e = decode_entity(lua_tointeger(L, -1));
  else if (type != LUA_TNIL)
    luaL_error(L, "halogen.%s: field '%s' must be an entity (got %s)", fn, field, luaL_typename(L, -1));
  lua_pop(L, 1);
  return e;
}

// --- values ----------------------------------------------------------------------------------

// A vector: {x=, y=, z=} or {a, b, c} (colours: {r=, g=, b=}) into v[0..n), n 2 or 3; a field
// left out keeps its value. Refused with an error naming the field: non-finite numbers, numbers
// beyond T's range (a float's, for T = float), magnitudes above `limit`.
template <class T>
void read_vec(lua_State* L, int idx, T* v, int n, const char* fn, const char* what, bool colour = false,
              double limit = std::numeric_limits<double>::infinity()) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) luaL_error(L, "halogen.%s: %s must be a table (got %s)", fn, what, luaL_typename(L, idx));
  static const char* const xyz[] = {"x", "y", "z"};
  static const char* const rgb[] = {"r", "g", "b"};
  for (int i = 0; i < n; ++i) {
    int type = lua_getfield(L, idx, colour ? rgb[i] : xyz[i]);
    if (type == LUA_TNIL) {
      lua_pop(L, 1);
      type = lua_geti(L, idx, i + 1);
    }
    if (type == LUA_TNUMBER) {
      const double x = lua_tonumber(L, -1);
      // NaN and infinities (and numbers beyond T's range) stop here, at the boundary: the
      // script fails with its name in the warning, the engine keeps the old value.
      if (!std::isfinite(static_cast<T>(x)))
        luaL_error(L, "halogen.%s: %s.%s is not a finite number (%f)", fn, what, colour ? rgb[i] : xyz[i], x);
      if (std::abs(x) > limit)
        luaL_error(L, "halogen.%s: %s.%s is out of range (%f; the limit is %f)", fn, what, colour ? rgb[i] : xyz[i],
                   x, limit);
      v[i] = static_cast<T>(x);
    } else if (type != LUA_TNIL)
      luaL_error(L, "halogen.%s: %s.%s must be a number (got %s)", fn, what, colour ? rgb[i] : xyz[i], luaL_typename(L, -1));
    lua_pop(L, 1);
  }
}

glm::vec3 check_vec3(lua_State* L, int idx, const char* fn, const char* what, glm::vec3 v) {
  read_vec(L, idx, &v.x, 3, fn, what);
  return v;
}

}  // namespace
// A world position: doubles (Transform::position), at most kMaxWorldCoordinate from the origin.
glm::dvec3 check_position(lua_State* L, int idx, const char* fn, glm::dvec3 v) {
  read_vec(L, idx, &v.x, 3, fn, "position", false, gameplay::kMaxWorldCoordinate);
  return v;
}

namespace {

template <class T>
void push_vec3(lua_State* L, glm::vec<3, T> v, bool colour = false) {
  lua_createtable(L, 0, 3);
  lua_pushnumber(L, v.x);
  lua_setfield(L, -2, colour ? "r" : "x");
  lua_pushnumber(L, v.y);
  lua_setfield(L, -2, colour ? "g" : "y");
  lua_pushnumber(L, v.z);
  lua_setfield(L, -2, colour ? "b" : "z");
}

// Quaternions are {x=, y=, z=, w=} (or {x, y, z, w}), normalised on the way in.
glm::quat check_quat(lua_State* L, int idx, const char* fn) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) luaL_error(L, "halogen.%s: rotation must be a table {x, y, z, w}", fn);
  static const char* const names[] = {"x", "y", "z", "w"};
  float q[4];
  for (int i = 0; i < 4; ++i) {
    int type = lua_getfield(L, idx, names[i]);
    if (type == LUA_TNIL) {
      lua_pop(L, 1);
      type = lua_geti(L, idx, i + 1);
    }
    if (type != LUA_TNUMBER) luaL_error(L, "halogen.%s: rotation.%s must be a number", fn, names[i]);
    q[i] = static_cast<float>(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  const glm::quat r(q[3], q[0], q[1], q[2]);
  const float len = glm::length(r);
  if (!(len > 1e-6f) || !std::isfinite(len)) luaL_error(L, "halogen.%s: rotation is not a valid quaternion", fn);
  return r / len;
}

void push_quat(lua_State* L, glm::quat q) {
  lua_createtable(L, 0, 4);
  lua_pushnumber(L, q.x);
  lua_setfield(L, -2, "x");
  lua_pushnumber(L, q.y);
  lua_setfield(L, -2, "y");
  lua_pushnumber(L, q.z);
  lua_setfield(L, -2, "z");
  lua_pushnumber(L, q.w);
  lua_setfield(L, -2, "w");
}

// Euler angles in degrees, {x = pitch, y = yaw, z = roll}, meaning glm::quat(radians(euler)):
// roll about Z, then yaw about Y, then pitch about X, in the parent's frame (R = Rz Ry Rx).
glm::quat quat_from_euler(glm::vec3 degrees) { return glm::quat(glm::radians(degrees)); }
glm::vec3 euler_from_quat(glm::quat q) { return glm::degrees(glm::eulerAngles(q)); }

// A scale: one number or {x, y, z}, each in [kMinScale, kMaxScale] (a zero, negative or NaN
// scale makes the world matrix singular or mirrored).
glm::vec3 check_scale(lua_State* L, int idx, const char* fn, glm::vec3 current) {
  glm::vec3 s = current;
  if (lua_type(L, idx) == LUA_TNUMBER)
    s = glm::vec3(static_cast<float>(lua_tonumber(L, idx)));
  else
    s = check_vec3(L, idx, fn, "scale", current);
  for (int i = 0; i < 3; ++i)
    if (!(s[i] >= render::limits::kMinScale && s[i] <= render::limits::kMaxScale)) {
      char range[96];  // lua_pushfstring has no %g
      std::snprintf(range, sizeof range, "%g; expected %g to %g", double(s[i]), double(render::limits::kMinScale),
                    double(render::limits::kMaxScale));
      luaL_error(L, "halogen.%s: scale%s is out of range (%s)", fn,
                 lua_type(L, idx) == LUA_TNUMBER ? "" : (i == 0 ? ".x" : i == 1 ? ".y" : ".z"), range);
    }
  return s;
}

}  // namespace
bool is_field(const char* key, const char* name) { return std::strcmp(key, name) == 0; }

// The string key of the lua_next pair on top (value at -1, key at -2), or an error.
const char* field_key(lua_State* L, const char* fn) {
  if (lua_type(L, -2) != LUA_TSTRING) luaL_error(L, "halogen.%s: table keys must be field names", fn);
  return lua_tostring(L, -2);
}

[[noreturn]] void unknown_field(lua_State* L, const char* fn, const char* key) {
  luaL_error(L, "halogen.%s: unknown field '%s' (docs/scripts.md lists them)", fn, key);
  std::abort();  // luaL_error does not return
}

namespace {

float check_number_field(lua_State* L, const char* fn, const char* key) {
  if (lua_type(L, -1) != LUA_TNUMBER) luaL_error(L, "halogen.%s: %s must be a number (got %s)", fn, key, luaL_typename(L, -1));
  const float v = static_cast<float>(lua_tonumber(L, -1));
  if (!std::isfinite(v)) luaL_error(L, "halogen.%s: %s is not a finite number (%f)", fn, key, lua_tonumber(L, -1));
  return v;
}

// A number field within [low, high] (the scene loader's ranges, render::limits).
float check_number_in(lua_State* L, const char* fn, const char* key, float low, float high) {
  const float v = check_number_field(L, fn, key);
  if (!(v >= low && v <= high)) {
    char range[96];  // lua_pushfstring has no %g
    std::snprintf(range, sizeof range, "%g; expected %g to %g", lua_tonumber(L, -1), double(low), double(high));
    luaL_error(L, "halogen.%s: %s is out of range (%s)", fn, key, range);
  }
  return v;
}

bool check_bool_field(lua_State* L, const char* fn, const char* key) {
  if (lua_type(L, -1) != LUA_TBOOLEAN) luaL_error(L, "halogen.%s: %s must be a boolean (got %s)", fn, key, luaL_typename(L, -1));
  return lua_toboolean(L, -1) != 0;
}

// Transform fields of a table at idx into `t`: position, rotation (quaternion), euler
// (degrees), scale. Other keys are left for the caller when `others` is true.
void apply_transform_fields(lua_State* L, int idx, Transform& t, const char* fn, bool others) {
  idx = lua_absindex(L, idx);
  const bool has_rotation = lua_getfield(L, idx, "rotation") != LUA_TNIL;
  const bool has_euler = lua_getfield(L, idx, "euler") != LUA_TNIL;
  lua_pop(L, 2);
  if (has_rotation && has_euler) luaL_error(L, "halogen.%s: give rotation or euler, not both", fn);
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    const char* key = field_key(L, fn);
    if (is_field(key, "position"))
      t.position = check_position(L, -1, fn, t.position);
    else if (is_field(key, "rotation"))
      t.rotation = check_quat(L, -1, fn);
    else if (is_field(key, "euler"))
      t.rotation = quat_from_euler(check_vec3(L, -1, fn, "euler", euler_from_quat(t.rotation)));
    else if (is_field(key, "scale"))
      t.scale = check_scale(L, -1, fn, t.scale);
    else if (!others)
      unknown_field(L, fn, key);
    lua_pop(L, 1);
  }
}

// --- lights ------------------------------------------------------------------------------

void apply_light_fields(lua_State* L, int idx, LightComponent& l, const char* fn) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) luaL_error(L, "halogen.%s: light fields must be a table", fn);
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    const char* key = field_key(L, fn);
    render::LocalLight& light = l.light;
    if (is_field(key, "type")) {
      const char* type = lua_tostring(L, -1);
      if (type != nullptr && std::strcmp(type, "spot") == 0)
        light.type = render::LocalLightType::spot;
      else if (type != nullptr && std::strcmp(type, "point") == 0)
        light.type = render::LocalLightType::point;
      else
        luaL_error(L, "halogen.%s: type must be \"point\" or \"spot\"", fn);
    } else if (is_field(key, "color")) {
      read_vec(L, -1, &light.color.x, 3, fn, "color", true);
    } else if (is_field(key, "intensity")) {
      light.intensity = check_number_in(L, fn, key, limits::kMinLightIntensity, limits::kMaxLightIntensity);
    } else if (is_field(key, "radius")) {
      light.radius = check_number_in(L, fn, key, limits::kMinLightRadius, limits::kMaxLightRadius);
    } else if (is_field(key, "inner_angle")) {
      light.inner_angle = glm::radians(check_number_in(L, fn, key, 0.0f, limits::kMaxSpotOuterDegrees));
    } else if (is_field(key, "outer_angle")) {
      light.outer_angle =
          glm::radians(check_number_in(L, fn, key, limits::kMinSpotOuterDegrees, limits::kMaxSpotOuterDegrees));
    } else if (is_field(key, "cast_shadows")) {
      light.cast_shadows = check_bool_field(L, fn, key);
    } else if (is_field(key, "enabled")) {
      l.enabled = check_bool_field(L, fn, key);
    } else {
      unknown_field(L, fn, key);
    }
    lua_pop(L, 1);
  }
  // As the scene loader: the inner cone inside the outer one (each checked above).
  if (l.light.inner_angle > l.light.outer_angle)
    luaL_error(L, "halogen.%s: inner_angle (%f) is wider than outer_angle (%f)", fn,
               double(glm::degrees(l.light.inner_angle)), double(glm::degrees(l.light.outer_angle)));
}

void push_light(lua_State* L, const LightComponent& l) {
  lua_createtable(L, 0, 8);
  lua_pushstring(L, l.light.type == render::LocalLightType::spot ? "spot" : "point");
  lua_setfield(L, -2, "type");
  push_vec3(L, l.light.color, true);
  lua_setfield(L, -2, "color");
  lua_pushnumber(L, l.light.intensity);
  lua_setfield(L, -2, "intensity");
  lua_pushnumber(L, l.light.radius);
  lua_setfield(L, -2, "radius");
  lua_pushnumber(L, glm::degrees(l.light.inner_angle));
  lua_setfield(L, -2, "inner_angle");
  lua_pushnumber(L, glm::degrees(l.light.outer_angle));
  lua_setfield(L, -2, "outer_angle");
  lua_pushboolean(L, l.light.cast_shadows);
  lua_setfield(L, -2, "cast_shadows");
  lua_pushboolean(L, l.enabled);
  lua_setfield(L, -2, "enabled");
}

// --- entity bindings -------------------------------------------------------------------------

int l_find(lua_State* L) {
  size_t len = 0;
  const char* name = luaL_checklstring(L, 1, &len);
  push_entity(L, host_of(L).find(std::string_view(name, len)));
  return 1;
}

int l_find_all(lua_State* L) {
  size_t len = 0;
  const char* name = luaL_checklstring(L, 1, &len);
  ScriptHost::State& host = host_of(L);
  host.find_all(std::string_view(name, len));  // into host.found: no vector lives in this frame
  lua_createtable(L, static_cast<int>(host.found.size()), 0);
  // The array part has room for every match: filling it allocates nothing, so cannot fail.
  for (std::size_t i = 0; i < host.found.size(); ++i) {
    push_entity(L, host.found[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int l_name(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "name");
  const gameplay::NameComponent* n = host_of(L).name(e);
  if (n == nullptr)
    lua_pushnil(L);
  else
    lua_pushlstring(L, n->name.data(), n->name.size());
  return 1;
}

int l_exists(lua_State* L) {
  lua_pushboolean(L, lua_isinteger(L, 1) && host_of(L).alive(decode_entity(lua_tointeger(L, 1))));
  return 1;
}

int l_describe(lua_State* L) {
  if (!lua_isinteger(L, 1)) return luaL_error(L, "halogen.describe: argument 1 must be an entity");
  lua_pushstring(L, describe(decode_entity(lua_tointeger(L, 1))).text);
  return 1;
}

void set_spawned_name(Spawned& sp, const char* name, size_t len) {
  sp.name.emplace();
  sp.name->name.assign(name, len);
}

// spawn{name=, position=, rotation=|euler=, scale=, light={...}}: a new entity with a
// Transform (and a NameComponent, a LightComponent when asked), usable at once.
int l_spawn(lua_State* L) {
  const char* fn = "spawn";
  Transform t;
  LightComponent light;
  bool has_light = false;
  const char* name = nullptr;
  size_t name_len = 0;
  if (!lua_isnoneornil(L, 1)) {
    luaL_checktype(L, 1, LUA_TTABLE);
    apply_transform_fields(L, 1, t, fn, true);
    lua_pushnil(L);
    while (lua_next(L, 1) != 0) {
      const char* key = field_key(L, fn);
      if (is_field(key, "name")) {
        if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "halogen.spawn: name must be a string");
        name = lua_tolstring(L, -1, &name_len);  // the table keeps the string alive
      } else if (is_field(key, "light")) {
        apply_light_fields(L, -1, light, fn);
        has_light = true;
      } else if (!is_field(key, "position") && !is_field(key, "rotation") && !is_field(key, "euler") &&
                 !is_field(key, "scale")) {
        unknown_field(L, fn, key);
      }
      lua_pop(L, 1);
    }
  }
  ScriptHost::State& host = host_of(L);
  const ecs::Entity e = host.spawn(t);
  if (is_null(e))
    return luaL_error(L, "halogen.spawn: more than %d spawns in one tick (ScriptConfig::spawn_reserve)",
                      static_cast<int>(host.config.spawn_reserve));
  Spawned& sp = *host.spawned_this_tick(e);
  if (name != nullptr) set_spawned_name(sp, name, name_len);
  if (has_light) sp.light = light;
  push_entity(L, e);
  return 1;
}

int l_destroy(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "destroy");
  if (!host_of(L).destroyable(e))
    return luaL_error(L,
                      "halogen.destroy: %s belongs to the engine or the level (scripts destroy only what scripts "
                      "spawned, or what the level marks \"destroyable\": true)",
                      describe(e).text);
  host_of(L).destroy(e);
  return 0;
}

// --- transform bindings -------------------------------------------------------------------

const Transform& read_transform(lua_State* L, int arg, const char* fn) {
  const ecs::Entity e = check_entity(L, arg, fn);
  const Transform* t = host_of(L).transform(e);
  if (t == nullptr) luaL_error(L, "halogen.%s: %s has no transform", fn, describe(e).text);
  return *t;
}
Transform& write_transform(lua_State* L, int arg, const char* fn) {
  const ecs::Entity e = check_entity(L, arg, fn);
  Transform* t = host_of(L).write_transform(e);
  if (t == nullptr) luaL_error(L, "halogen.%s: %s has no transform", fn, describe(e).text);
  return *t;
}

int l_get_transform(lua_State* L) {
  const Transform t = read_transform(L, 1, "get_transform");
  lua_createtable(L, 0, 3);
  push_vec3(L, t.position);
  lua_setfield(L, -2, "position");
  push_quat(L, t.rotation);
  lua_setfield(L, -2, "rotation");
  push_vec3(L, t.scale);
  lua_setfield(L, -2, "scale");
  return 1;
}

int l_set_transform(lua_State* L) {
  luaL_checktype(L, 2, LUA_TTABLE);
  Transform t = read_transform(L, 1, "set_transform");
  apply_transform_fields(L, 2, t, "set_transform", false);
  write_transform(L, 1, "set_transform") = t;
  return 0;
}

int l_get_position(lua_State* L) {
  push_vec3(L, read_transform(L, 1, "get_position").position);
  return 1;
}
int l_set_position(lua_State* L) {
  const glm::dvec3 p = check_position(L, 2, "set_position", read_transform(L, 1, "set_position").position);
  write_transform(L, 1, "set_position").position = p;
  return 0;
}
int l_get_rotation(lua_State* L) {
  push_quat(L, read_transform(L, 1, "get_rotation").rotation);
  return 1;
}
int l_set_rotation(lua_State* L) {
  read_transform(L, 1, "set_rotation");
  const glm::quat q = check_quat(L, 2, "set_rotation");
  write_transform(L, 1, "set_rotation").rotation = q;
  return 0;
}
int l_get_euler(lua_State* L) {
  push_vec3(L, euler_from_quat(read_transform(L, 1, "get_euler").rotation));
  return 1;
}
int l_set_euler(lua_State* L) {
  const glm::vec3 current = euler_from_quat(read_transform(L, 1, "set_euler").rotation);
  const glm::vec3 e = check_vec3(L, 2, "set_euler", "euler", current);
  write_transform(L, 1, "set_euler").rotation = quat_from_euler(e);
  return 0;
}
int l_get_scale(lua_State* L) {
  push_vec3(L, read_transform(L, 1, "get_scale").scale);
  return 1;
}
int l_set_scale(lua_State* L) {
  const glm::vec3 s = check_scale(L, 2, "set_scale", read_transform(L, 1, "set_scale").scale);
  write_transform(L, 1, "set_scale").scale = s;
  return 0;
}

// --- light bindings ----------------------------------------------------------------------

int l_has_light(lua_State* L) {
  lua_pushboolean(L, host_of(L).light(check_entity(L, 1, "has_light")) != nullptr);
  return 1;
}

int l_get_light(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "get_light");
  const LightComponent* l = host_of(L).light(e);
  if (l == nullptr) return luaL_error(L, "halogen.get_light: %s has no light", describe(e).text);
  push_light(L, *l);
  return 1;
}

int l_set_light(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "set_light");
  const LightComponent* current = host_of(L).light(e);
  if (current == nullptr) return luaL_error(L, "halogen.set_light: %s has no light", describe(e).text);
  LightComponent l = *current;  // applied whole, or not at all when a field is wrong
  apply_light_fields(L, 2, l, "set_light");
  *host_of(L).write_light(e) = l;
  return 0;
}

// --- decals ----------------------------------------------------------------------------------

// The fields of the table at `index` into `t` (position) and `d` (normal, size, depth,
// material, lifetime) and, where `name` is given, the name; the normal is checked and
// normalised and the material checked against the level's kinds. Raises a Lua error naming `fn`
// and the field on anything wrong (the caller applies `t` and `d` only after it returns).
void apply_decal_fields(lua_State* L, int index, const char* fn, Transform& t, DecalComponent& d, const char** name,
                        size_t* name_len) {
  luaL_checktype(L, index, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    const char* key = field_key(L, fn);
    if (is_field(key, "position")) {
      t.position = check_position(L, -1, fn, t.position);
    } else if (is_field(key, "normal")) {
      d.normal = check_vec3(L, -1, fn, "normal", d.normal);
    } else if (is_field(key, "size")) {
      if (lua_type(L, -1) == LUA_TNUMBER)
        d.size = glm::vec2(static_cast<float>(lua_tonumber(L, -1)));
      else
        read_vec(L, -1, &d.size.x, 2, fn, "size");
    } else if (is_field(key, "depth")) {
      d.depth = check_number_field(L, fn, key);
    } else if (is_field(key, "material")) {
      if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 0) luaL_error(L, "halogen.%s: material must be an integer >= 0", fn);
      d.material = static_cast<std::uint32_t>(lua_tointeger(L, -1));
    } else if (is_field(key, "lifetime")) {
      d.lifetime = check_number_field(L, fn, key);
      if (!(d.lifetime >= 0.0f)) luaL_error(L, "halogen.%s: lifetime must be >= 0 (0: forever)", fn);
    } else if (is_field(key, "name") && name != nullptr) {
      if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "halogen.%s: name must be a string", fn);
      *name = lua_tolstring(L, -1, name_len);
    } else {
      unknown_field(L, fn, key);
    }
    lua_pop(L, 1);
  }
  const float len = glm::length(d.normal);
  if (!(len > 1e-6f) || !std::isfinite(len)) luaL_error(L, "halogen.%s: normal must be a non-zero vector", fn);
  d.normal /= len;
  const ScriptHost::State& host = host_of(L);
  if (d.material >= host.config.decal_kinds)
    luaL_error(L, "halogen.%s: material %d, and the level has %d decal kinds", fn, int(d.material),
               int(host.config.decal_kinds));
}

// spawn_decal{position=, normal=, size=number|{x, y}, depth=, material=, lifetime=, name=}:
// an entity with Transform (at position) and DecalComponent. Its age and death are gameplay's.
int l_spawn_decal(lua_State* L) {
  const char* fn = "spawn_decal";
  Transform t;
  DecalComponent d;
  const char* name = nullptr;
  size_t name_len = 0;
  apply_decal_fields(L, 1, fn, t, d, &name, &name_len);
  ScriptHost::State& host = host_of(L);
  const ecs::Entity e = host.spawn(t);
  if (is_null(e))
    return luaL_error(L, "halogen.spawn_decal: more than %d spawns in one tick (ScriptConfig::spawn_reserve)",
                      static_cast<int>(host.config.spawn_reserve));
  Spawned& sp = *host.spawned_this_tick(e);
  sp.decal = d;
  if (name != nullptr) set_spawned_name(sp, name, name_len);
  push_entity(L, e);
  return 1;
}

// set_decal(e, {position=, normal=, size=, depth=, material=, lifetime=}): changes a decal a
// script spawned (or the level marked destroyable), applied whole or not at all; its age goes on.
// Removing one is destroy(e).
int l_set_decal(lua_State* L) {
  const char* fn = "set_decal";
  const ecs::Entity e = check_entity(L, 1, fn);
  ScriptHost::State& host = host_of(L);
  const DecalComponent* current = host.decal(e);
  if (current == nullptr) return luaL_error(L, "halogen.set_decal: %s has no decal", describe(e).text);
  if (!host.destroyable(e))
    return luaL_error(L, "halogen.set_decal: %s is the level's (scripts change only the decals they spawned)",
                      describe(e).text);
  Transform t = *host.transform(e);
  DecalComponent d = *current;
  apply_decal_fields(L, 2, fn, t, d, nullptr, nullptr);
  *host.write_transform(e) = t;
  *host.write_decal(e) = d;
  return 0;
}

int l_get_decal(lua_State* L) {
  const ecs::Entity e = check_entity(L, 1, "get_decal");
  const DecalComponent* d = host_of(L).decal(e);
  if (d == nullptr) return luaL_error(L, "halogen.get_decal: %s has no decal", describe(e).text);
  lua_createtable(L, 0, 6);
  push_vec3(L, d->normal);
  lua_setfield(L, -2, "normal");
  lua_createtable(L, 0, 2);
  lua_pushnumber(L, d->size.x);
  lua_setfield(L, -2, "x");
  lua_pushnumber(L, d->size.y);
  lua_setfield(L, -2, "y");
  lua_setfield(L, -2, "size");
  lua_pushnumber(L, d->depth);
  lua_setfield(L, -2, "depth");
  lua_pushinteger(L, d->material);
  lua_setfield(L, -2, "material");
  lua_pushnumber(L, d->lifetime);
  lua_setfield(L, -2, "lifetime");
  lua_pushnumber(L, d->age);
  lua_setfield(L, -2, "age");
  return 1;
}

// --- timers ----------------------------------------------------------------------------------

int add_timer(lua_State* L, const char* fn, bool repeat) {
  const double seconds = luaL_checknumber(L, 1);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  if (repeat ? !(seconds > 0.0) : !(seconds >= 0.0))
    return luaL_error(L, "halogen.%s: seconds must be %s (got %f)", fn, repeat ? "> 0" : ">= 0", seconds);
  Script& s = script_of(L);
  s.timers.reserve(s.timers.size() + 1);  // may throw: before the reference exists
  lua_pushvalue(L, 2);
  const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
  Timer timer;
  timer.id = s.next_timer++;
  timer.due = s.host->time + seconds;
  timer.period = repeat ? seconds : 0.0;
  timer.fn = ref;
  s.timers.push_back(timer);  // capacity reserved above: cannot throw
  lua_pushinteger(L, timer.id);
  return 1;
}

int l_after(lua_State* L) { return add_timer(L, "after", false); }
int l_every(lua_State* L) { return add_timer(L, "every", true); }

int l_cancel(lua_State* L) {
  const lua_Integer id = luaL_checkinteger(L, 1);
  Script& s = script_of(L);
  for (std::size_t i = 0; i < s.timers.size(); ++i) {
    if (s.timers[i].id != id) continue;
    luaL_unref(L, LUA_REGISTRYINDEX, s.timers[i].fn);
    s.timers.erase(s.timers.begin() + static_cast<std::ptrdiff_t>(i));
    lua_pushboolean(L, 1);
    return 1;
  }
  lua_pushboolean(L, 0);
  return 1;
}

// --- events, time, random, log ------------------------------------------------------------

struct EventFields {
  const char* name = nullptr;
  size_t name_len = 0;
  ecs::Entity entity = ecs::null_entity;
  ecs::Entity source = ecs::null_entity;
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};
  double value = 0.0;
  const char* text = nullptr;
  size_t text_len = 0;
};

// The only place an Event (with its strings) is built: no Lua call in here.
void raise_event(ScriptHost::State& host, const EventFields& f) {
  gameplay::Event e;
  e.name.assign(f.name, f.name_len);
  e.entity = f.entity;
  e.source = f.source;
  e.position = f.position;
  e.normal = f.normal;
  e.value = f.value;
  if (f.text != nullptr) e.text.assign(f.text, f.text_len);
  host.events.raise(std::move(e));
}

// raise(name, {entity=, source=, position=, normal=, value=, text=}): visible to every script's
// on_event (and other systems) next tick. source defaults to self.
int l_raise(lua_State* L) {
  const char* fn = "raise";
  EventFields f;
  f.name = luaL_checklstring(L, 1, &f.name_len);
  f.source = script_of(L).entity;
  if (!lua_isnoneornil(L, 2)) {
    luaL_checktype(L, 2, LUA_TTABLE);
    f.entity = opt_entity_field(L, 2, "entity", fn, f.entity);
    f.source = opt_entity_field(L, 2, "source", fn, f.source);
    lua_pushnil(L);
    while (lua_next(L, 2) != 0) {
      const char* key = field_key(L, fn);
      if (is_field(key, "position")) {
        f.position = check_vec3(L, -1, fn, "position", f.position);
      } else if (is_field(key, "normal")) {
        f.normal = check_vec3(L, -1, fn, "normal", f.normal);
      } else if (is_field(key, "value")) {
        if (lua_type(L, -1) != LUA_TNUMBER) luaL_error(L, "halogen.raise: value must be a number");
        f.value = lua_tonumber(L, -1);
      } else if (is_field(key, "text")) {
        if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "halogen.raise: text must be a string");
        f.text = lua_tolstring(L, -1, &f.text_len);  // kept alive by the table
      } else if (!is_field(key, "entity") && !is_field(key, "source")) {
        unknown_field(L, fn, key);
      }
      lua_pop(L, 1);
    }
  }
  raise_event(host_of(L), f);
  return 0;
}

int l_time(lua_State* L) {
  lua_pushnumber(L, host_of(L).time);
  return 1;
}

int l_tick(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(host_of(L).tick));
  return 1;
}

int l_log(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int i = 1; i <= n; ++i) {
    if (i > 1) luaL_addchar(&b, ' ');
    luaL_tolstring(L, i, nullptr);
    luaL_addvalue(&b);
  }
  luaL_pushresult(&b);
  size_t len = 0;
  const char* line = lua_tolstring(L, -1, &len);
  host_of(L).log(script_of(L), std::string_view(line, len));
  return 0;
}

// halogen.<missing>: say so by name instead of "attempt to call a nil value".
int l_missing(lua_State* L) {
  const char* key = lua_tostring(L, 2);
  return luaL_error(L, "halogen.%s is not part of the scripting API (docs/scripts.md)", key ? key : "?");
}

}  // namespace

ecs::Entity decode_entity(long long handle) {
  const auto u = static_cast<std::uint64_t>(handle);
  return ecs::Entity{static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(u >> 32)};
}

void push_entity(lua_State* L, ecs::Entity e) {
  if (is_null(e)) {
    lua_pushnil(L);
    return;
  }
  lua_pushinteger(L, static_cast<lua_Integer>((std::uint64_t{e.generation} << 32) | e.index));
}

void push_event(lua_State* L, const gameplay::Event& e) {
  lua_pushlstring(L, e.name.data(), e.name.size());
  lua_createtable(L, 0, 6);
  push_entity(L, e.entity);
  lua_setfield(L, -2, "entity");
  push_entity(L, e.source);
  lua_setfield(L, -2, "source");
  push_vec3(L, e.position);
  lua_setfield(L, -2, "position");
  push_vec3(L, e.normal);
  lua_setfield(L, -2, "normal");
  lua_pushnumber(L, e.value);
  lua_setfield(L, -2, "value");
  lua_pushlstring(L, e.text.data(), e.text.size());
  lua_setfield(L, -2, "text");
}

void install_api(lua_State* L) {
  const luaL_Reg api[] = {
      {"find", guarded<l_find>},
      {"find_all", guarded<l_find_all>},
      {"name", guarded<l_name>},
      {"exists", guarded<l_exists>},
      {"describe", guarded<l_describe>},
      {"spawn", guarded<l_spawn>},
      {"destroy", guarded<l_destroy>},
      {"get_transform", guarded<l_get_transform>},
      {"set_transform", guarded<l_set_transform>},
      {"get_position", guarded<l_get_position>},
      {"set_position", guarded<l_set_position>},
      {"get_rotation", guarded<l_get_rotation>},
      {"set_rotation", guarded<l_set_rotation>},
      {"get_euler", guarded<l_get_euler>},
      {"set_euler", guarded<l_set_euler>},
      {"get_scale", guarded<l_get_scale>},
      {"set_scale", guarded<l_set_scale>},
      {"has_light", guarded<l_has_light>},
      {"get_light", guarded<l_get_light>},
      {"set_light", guarded<l_set_light>},
      {"spawn_decal", guarded<l_spawn_decal>},
      {"get_decal", guarded<l_get_decal>},
      {"set_decal", guarded<l_set_decal>},
      {"after", guarded<l_after>},
      {"every", guarded<l_every>},
      {"cancel", guarded<l_cancel>},
      {"raise", guarded<l_raise>},
      {"time", guarded<l_time>},
      {"tick", guarded<l_tick>},
      {"log", guarded<l_log>},
      {nullptr, nullptr},
  };
  luaL_newlib(L, api);
  install_post_api(L);
  install_particle_api(L);
  install_hierarchy_api(L);
  install_probe_api(L);
  lua_getglobal(L, LUA_MATHLIBNAME);  // halogen.random is math.random: one generator per script
  lua_getfield(L, -1, "random");
  lua_setfield(L, -3, "random");
  lua_pop(L, 1);
  lua_createtable(L, 0, 1);
  lua_pushcfunction(L, l_missing);
  lua_setfield(L, -2, "__index");
  lua_setmetatable(L, -2);
  lua_setglobal(L, "halogen");

  lua_pushcfunction(L, guarded<l_log>);
  lua_setglobal(L, "print");

  const Script& s = script_of(L);
  push_entity(L, s.entity);
  lua_setglobal(L, "self");
  lua_createtable(L, 0, static_cast<int>(s.params.size()));
  for (const auto& [key, value] : s.params) {
    lua_pushlstring(L, value.data(), value.size());
    lua_setfield(L, -2, key.c_str());
  }
  lua_setglobal(L, "params");
}

}  // namespace halogen::scripts
