// halogen.get_post() and halogen.set_post{...} (docs/scripts.md "Post-processing"): the level's
// post-processing (its first enabled PostProcessComponent) read and changed from Lua, so a
// script can animate exposure, bloom, the colour-correction curves and their depths, grain and
// motion blur; extraction bakes the changed curves into the next frame's LUTs. Installed into
// the `halogen` table by install_api (lua_api.cpp). As there, nothing with a destructor lives
// across a call that can raise a Lua error: fields are read into plain values first.
#include <cstdio>
#include <cstring>
#include <exception>

#include <lua.hpp>

#include "halogen/render/post.h"
#include "lua_api.h"
#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

// The post settings a script may change: PostProcess without its LUTs (trivially
// destructible, so a Lua error may jump over it).
struct Knobs {
  float exposure;
  render::ToneCurve tone;
  float white;
  render::Bloom bloom;
  bool color_enabled;
  render::ColorGrade near_grade, far_grade;
  float near_depth, far_depth;
  uint32_t lut_size;
  render::FilmGrain grain;
  render::MotionBlur motion_blur;
  render::DepthOfField dof;
  render::LensReflections lens;
};

Knobs knobs_of(const render::PostProcess& p) {
  return {p.exposure,         p.tone,       p.white,           p.bloom,          p.color.enabled, p.color.near_grade,
          p.color.far_grade,  p.color.near_depth, p.color.far_depth, p.color.lut_size, p.grain,         p.motion_blur,
          p.dof,              p.lens};
}

void set_number(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}
void set_bool(lua_State* L, const char* key, bool v) {
  lua_pushboolean(L, v);
  lua_setfield(L, -2, key);
}
void set_rgb(lua_State* L, const char* key, glm::vec3 c) {
  lua_createtable(L, 0, 3);
  set_number(L, "r", c.x);
  set_number(L, "g", c.y);
  set_number(L, "b", c.z);
  lua_setfield(L, -2, key);
}
void push_grade(lua_State* L, const render::ColorGrade& g) {
  lua_createtable(L, 0, 5);
  set_rgb(L, "shadows", g.shadows);
  set_rgb(L, "midtones", g.midtones);
  set_rgb(L, "highlights", g.highlights);
  set_number(L, "contrast", g.contrast);
  set_number(L, "brightness", g.brightness);
}

const render::PostProcess* level_post(lua_State* L, const char* fn) {
  const gameplay::PostProcessComponent* p = script_of(L).host->post();
  if (p == nullptr) luaL_error(L, "halogen.%s: the level has no post-processing (no \"post\" in its file)", fn);
  return &p->post;
}

int l_get_post(lua_State* L) {
  const render::PostProcess& p = *level_post(L, "get_post");
  lua_createtable(L, 0, 8);
  set_number(L, "exposure", p.exposure);
  lua_pushstring(L, render::tone_curve_name(p.tone));
  lua_setfield(L, -2, "tone");
  set_number(L, "white", p.white);
  lua_createtable(L, 0, 5);
  set_bool(L, "enabled", p.bloom.enabled);
  set_number(L, "threshold", p.bloom.threshold);
  set_number(L, "knee", p.bloom.knee);
  set_number(L, "intensity", p.bloom.intensity);
  lua_pushinteger(L, p.bloom.levels);
  lua_setfield(L, -2, "levels");
  lua_setfield(L, -2, "bloom");
  lua_createtable(L, 0, 5);
  set_bool(L, "enabled", p.color.enabled);
  push_grade(L, p.color.near_grade);
  lua_setfield(L, -2, "near");
  push_grade(L, p.color.far_grade);
  lua_setfield(L, -2, "far");
  set_number(L, "near_depth", p.color.near_depth);
  set_number(L, "far_depth", p.color.far_depth);
  lua_setfield(L, -2, "color");
  lua_createtable(L, 0, 2);
  set_bool(L, "enabled", p.grain.enabled);
  set_number(L, "intensity", p.grain.intensity);
  lua_setfield(L, -2, "grain");
  lua_createtable(L, 0, 3);
  set_bool(L, "enabled", p.motion_blur.enabled);
  set_number(L, "shutter", p.motion_blur.shutter);
  set_number(L, "threshold_px", p.motion_blur.threshold_px);
  lua_setfield(L, -2, "motion_blur");
  lua_createtable(L, 0, 5);
  set_bool(L, "enabled", p.dof.enabled);
  set_number(L, "focus_distance", p.dof.focus_distance);
  set_number(L, "focus_range", p.dof.focus_range);
  set_number(L, "transition", p.dof.transition);
  set_number(L, "max_radius_px", p.dof.max_radius_px);
  lua_setfield(L, -2, "dof");
  lua_createtable(L, 0, 6);
  set_bool(L, "enabled", p.lens.enabled);
  set_number(L, "intensity", p.lens.intensity);
  lua_pushinteger(L, p.lens.ghosts);
  lua_setfield(L, -2, "ghosts");
  set_number(L, "ghost_spacing", p.lens.ghost_spacing);
  set_number(L, "halo_radius", p.lens.halo_radius);
  set_number(L, "halo_intensity", p.lens.halo_intensity);
  lua_setfield(L, -2, "lens");
  return 1;
}

// The table at `idx` key by key: each key must be one of `names` (NULL-terminated), and
// `read(i)` reads the value (at -1) of names[i]. Unknown keys are errors naming the key.
template <class Read>
void each_field(lua_State* L, int idx, const char* fn, const char* what, const char* const* names, Read read) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) luaL_error(L, "halogen.%s: %s must be a table (got %s)", fn, what, luaL_typename(L, idx));
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) luaL_error(L, "halogen.%s: %s: keys must be field names", fn, what);
    const char* key = lua_tostring(L, -2);
    int i = 0;
    while (names[i] && std::strcmp(names[i], key) != 0) ++i;
    if (!names[i]) luaL_error(L, "halogen.%s: %s: unknown field '%s' (docs/scripts.md lists them)", fn, what, key);
    read(i, key);
    lua_pop(L, 1);
  }
}

float number(lua_State* L, const char* fn, const char* key) {
  if (lua_type(L, -1) != LUA_TNUMBER) luaL_error(L, "halogen.%s: %s must be a number (got %s)", fn, key, luaL_typename(L, -1));
  return static_cast<float>(lua_tonumber(L, -1));
}
bool boolean(lua_State* L, const char* fn, const char* key) {
  if (lua_type(L, -1) != LUA_TBOOLEAN) luaL_error(L, "halogen.%s: %s must be a boolean (got %s)", fn, key, luaL_typename(L, -1));
  return lua_toboolean(L, -1) != 0;
}
glm::vec3 rgb(lua_State* L, const char* fn, const char* key, glm::vec3 v) {
  static const char* const names[] = {"r", "g", "b", nullptr};
  each_field(L, -1, fn, key, names, [&](int i, const char* k) { v[i] = number(L, fn, k); });
  return v;
}
void read_grade(lua_State* L, const char* fn, const char* what, render::ColorGrade& g) {
  static const char* const names[] = {"shadows", "midtones", "highlights", "contrast", "brightness", nullptr};
  each_field(L, -1, fn, what, names, [&](int i, const char* k) {
    switch (i) {
      case 0: g.shadows = rgb(L, fn, k, g.shadows); break;
      case 1: g.midtones = rgb(L, fn, k, g.midtones); break;
      case 2: g.highlights = rgb(L, fn, k, g.highlights); break;
      case 3: g.contrast = number(L, fn, k); break;
      default: g.brightness = number(L, fn, k); break;
    }
  });
}

void read_knobs(lua_State* L, const char* fn, Knobs& k) {
  static const char* const top[] = {"exposure", "tone",        "white", "bloom", "color",
                                    "grain",    "motion_blur", "dof",   "lens",  nullptr};
  each_field(L, 1, fn, "argument 1", top, [&](int i, const char* key) {
    switch (i) {
      case 0: k.exposure = number(L, fn, key); break;
      case 1: {
        const char* name = lua_tostring(L, -1);
        if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "halogen.%s: tone must be a string", fn);
        bool found = false;
        for (render::ToneCurve c : {render::ToneCurve::clamp, render::ToneCurve::reinhard, render::ToneCurve::aces})
          if (std::strcmp(name, render::tone_curve_name(c)) == 0) k.tone = c, found = true;
        if (!found) luaL_error(L, "halogen.%s: tone must be \"clamp\", \"reinhard\" or \"aces\" (got \"%s\")", fn, name);
        break;
      }
      case 2: k.white = number(L, fn, key); break;
      case 3: {
        static const char* const names[] = {"enabled", "threshold", "knee", "intensity", "levels", nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.bloom.enabled = boolean(L, fn, f);
          if (j == 1) k.bloom.threshold = number(L, fn, f);
          if (j == 2) k.bloom.knee = number(L, fn, f);
          if (j == 3) k.bloom.intensity = number(L, fn, f);
          if (j == 4) {
            const float levels = number(L, fn, f);
            if (!(levels >= 1.0f && levels <= float(render::kMaxBloomLevels) && levels == float(int(levels))))
              luaL_error(L, "halogen.%s: bloom.levels must be a whole number in 1..%d", fn, int(render::kMaxBloomLevels));
            k.bloom.levels = static_cast<uint32_t>(levels);
          }
        });
        break;
      }
      case 4: {
        static const char* const names[] = {"enabled", "near", "far", "near_depth", "far_depth", nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.color_enabled = boolean(L, fn, f);
          if (j == 1) read_grade(L, fn, "color.near", k.near_grade);
          if (j == 2) read_grade(L, fn, "color.far", k.far_grade);
          if (j == 3) k.near_depth = number(L, fn, f);
          if (j == 4) k.far_depth = number(L, fn, f);
        });
        break;
      }
      case 5: {
        static const char* const names[] = {"enabled", "intensity", nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.grain.enabled = boolean(L, fn, f);
          if (j == 1) k.grain.intensity = number(L, fn, f);
        });
        break;
      }
      case 7: {
        static const char* const names[] = {"enabled", "focus_distance", "focus_range", "transition", "max_radius_px",
                                            nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.dof.enabled = boolean(L, fn, f);
          if (j == 1) k.dof.focus_distance = number(L, fn, f);
          if (j == 2) k.dof.focus_range = number(L, fn, f);
          if (j == 3) k.dof.transition = number(L, fn, f);
          if (j == 4) k.dof.max_radius_px = number(L, fn, f);
        });
        break;
      }
      case 8: {
        static const char* const names[] = {"enabled",     "intensity",      "ghosts", "ghost_spacing",
                                            "halo_radius", "halo_intensity", nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.lens.enabled = boolean(L, fn, f);
          if (j == 1) k.lens.intensity = number(L, fn, f);
          if (j == 2) {
            const float ghosts = number(L, fn, f);
            if (!(ghosts >= 1.0f && ghosts <= 8.0f && ghosts == float(int(ghosts))))
              luaL_error(L, "halogen.%s: lens.ghosts must be a whole number in 1..8", fn);
            k.lens.ghosts = static_cast<uint32_t>(ghosts);
          }
          if (j == 3) k.lens.ghost_spacing = number(L, fn, f);
          if (j == 4) k.lens.halo_radius = number(L, fn, f);
          if (j == 5) k.lens.halo_intensity = number(L, fn, f);
        });
        break;
      }
      default: {
        static const char* const names[] = {"enabled", "shutter", "threshold_px", nullptr};
        each_field(L, -1, fn, key, names, [&](int j, const char* f) {
          if (j == 0) k.motion_blur.enabled = boolean(L, fn, f);
          if (j == 1) k.motion_blur.shutter = number(L, fn, f);
          if (j == 2) k.motion_blur.threshold_px = number(L, fn, f);
        });
        break;
      }
    }
  });
}

// The checks of render::validate_post, and the whole change applied, or nothing.
void apply(ScriptHost::State& host, const Knobs& k) {
  gameplay::PostProcessComponent* target = host.write_post();
  render::PostProcess p;  // without LUTs: validate_post reads only the settings
  p.exposure = k.exposure;
  p.tone = k.tone;
  p.white = k.white;
  p.bloom = k.bloom;
  p.color.enabled = k.color_enabled;
  p.color.near_grade = k.near_grade;
  p.color.far_grade = k.far_grade;
  p.color.near_depth = k.near_depth;
  p.color.far_depth = k.far_depth;
  p.color.lut_size = k.lut_size;
  p.grain = k.grain;
  p.motion_blur = k.motion_blur;
  p.dof = k.dof;
  p.lens = k.lens;
  render::validate_post(p, "halogen.set_post");  // throws: guarded makes it the Lua error
  target->post = std::move(p);
}

int l_set_post(lua_State* L) {
  const render::PostProcess* current = level_post(L, "set_post");
  Knobs k = knobs_of(*current);
  read_knobs(L, "set_post", k);
  char what[256] = {};
  try {
    apply(*script_of(L).host, k);
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(what, sizeof what, "%s", e.what());
  }
  return luaL_error(L, "%s", what);
}

}  // namespace

void install_post_api(lua_State* L) {
  lua_pushcfunction(L, l_get_post);
  lua_setfield(L, -2, "get_post");
  lua_pushcfunction(L, l_set_post);
  lua_setfield(L, -2, "set_post");
}

}  // namespace halogen::scripts
