// See lua_limits.h. Each wrapper keeps the original function as its first upvalue and calls it
// with the arguments it was given, so results and error messages are Lua's own.
#include "lua_limits.h"

#include <cmath>

#include <lua.hpp>

#include "lua_state.h"
#include "script_state.h"

namespace halogen::scripts {
namespace {

// Calls upvalue 1 with every argument on the stack; returns how many results it left there.
int call_upvalue_with_arguments(lua_State* L) {
  const int nargs = lua_gettop(L);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, nargs, LUA_MULTRET);
  return lua_gettop(L);
}

// Calls upvalue 1 with every argument and returns all it returns, then checks the deadline.
int call_original(lua_State* L) {
  const int results = call_upvalue_with_arguments(L);
  check_deadline(L);
  return results;
}

// setmetatable(t, mt) without __gc in mt. A metatable given __gc later does not make t
// finalizable (Lua marks objects at setmetatable), and scripts can create no userdata, so this
// is the only way a script could get a finalizer.
int l_setmetatable(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushstring(L, "__gc");
    const int type = lua_rawget(L, 2);
    lua_pop(L, 1);
    if (type != LUA_TNIL)
      return luaL_error(L, "setmetatable: __gc metamethods are not allowed in scripts (a finalizer runs outside the "
                           "instruction budget and the deadline; docs/scripts.md)");
  }
  return call_original(L);
}

// Upvalue 2: 0 find, 1 match, 2 gmatch, 3 gsub.
int l_pattern(lua_State* L) {
  static const char* const names[] = {"find", "match", "gmatch", "gsub"};
  const lua_Integer which = lua_tointeger(L, lua_upvalueindex(2));
  const bool plain = which == 0 && lua_toboolean(L, 4);
  if (!plain && (lua_type(L, 1) == LUA_TSTRING || lua_type(L, 1) == LUA_TNUMBER) &&
      (lua_type(L, 2) == LUA_TSTRING || lua_type(L, 2) == LUA_TNUMBER)) {
    std::size_t n = 0, np = 0;
    lua_tolstring(L, 1, &n);
    const char* p = lua_tolstring(L, 2, &np);
    const double cost = pattern_steps_log10(n, std::string_view(p, np), which <= 1);
    if (cost > kMaxPatternStepsLog10)
      return luaL_error(L,
                        "string.%s: pattern too costly for a subject of %I bytes (up to 1e%d matcher steps, "
                        "the limit is 1e%d; docs/scripts.md)",
                        names[which], static_cast<lua_Integer>(n), static_cast<int>(std::ceil(cost)),
                        static_cast<int>(kMaxPatternStepsLog10));
  }
  return call_original(L);
}

std::size_t memory_limit(lua_State* L) { return script_of(L).memory.limit; }

// string.rep(s, n[, sep]): refused past the memory cap before any work (an empty s repeated
// 2^50 times is no memory but a loop of 2^50 steps inside Lua's C code).
int l_rep(lua_State* L) {
  std::size_t len = 0, sep = 0;
  luaL_checklstring(L, 1, &len);
  const lua_Integer n = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &sep);
  const double total = static_cast<double>(n) * static_cast<double>(len + sep);
  const auto cap = static_cast<double>(memory_limit(L));
  if (n > 0 && (static_cast<double>(n) > cap || total > cap))
    return luaL_error(L, "string.rep: %I copies of %I bytes are over the script's memory cap of %I bytes",
                      n, static_cast<lua_Integer>(len + sep), static_cast<lua_Integer>(memory_limit(L)));
  return call_original(L);
}

// table.move(a1, f, e, t[, a2]): at most as many elements as the memory cap could hold (Lua
// would walk a range of 2^62 nils without allocating anything).
int l_move(lua_State* L) {
  const lua_Integer f = luaL_checkinteger(L, 2);
  const lua_Integer e = luaL_checkinteger(L, 3);
  if (e >= f) {
    const double count = static_cast<double>(e) - static_cast<double>(f) + 1.0;
    const double most = static_cast<double>(memory_limit(L)) / 16.0;  // one TValue per element
    if (count > most)
      return luaL_error(L, "table.move: %f elements are more than the script's memory cap can hold (%f)", count, most);
  }
  return call_original(L);
}

// coroutine.resume(co, ...) and coroutine.close(co): the coroutine's first step is paid before
// Lua's own function runs it (lua_state.h, before_coroutine_runs), and a limit it ran into is
// raised in the caller too.
int l_run_coroutine(lua_State* L) {
  before_coroutine_runs(L, lua_tothread(L, 1));
  const int results = call_upvalue_with_arguments(L);
  after_coroutine_ran(L);
  return results;
}

// The function coroutine.wrap returns, around Lua's own (upvalue 1, which resumes the thread in
// upvalue 2). Lua's adds the caller's position to an error message; called from here it would
// find this C function instead, so the position is added here, as Lua would.
int l_wrapped(lua_State* L) {
  before_coroutine_runs(L, lua_tothread(L, lua_upvalueindex(2)));
  const int nargs = lua_gettop(L);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  const int status = lua_pcall(L, nargs, LUA_MULTRET, 0);
  after_coroutine_ran(L);
  if (status != LUA_OK) {
    if (status != LUA_ERRMEM && lua_type(L, -1) == LUA_TSTRING) {
      luaL_where(L, 1);
      lua_insert(L, -2);
      lua_concat(L, 2);
    }
    return lua_error(L);
  }
  return lua_gettop(L);
}

// coroutine.wrap(f): Lua's wrapper function (whose one upvalue is the new thread), wrapped.
int l_wrap(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  if (lua_getupvalue(L, -1, 1) == nullptr || lua_type(L, -1) != LUA_TTHREAD)
    return luaL_error(L, "coroutine.wrap: Lua's wrapper holds no thread (an unsupported Lua release)");
  lua_pushcclosure(L, l_wrapped, 2);
  return 1;
}

void wrap(lua_State* L, const char* lib, const char* name, lua_CFunction f, int extra = -1) {
  lua_getglobal(L, lib);
  lua_getfield(L, -1, name);
  int upvalues = 1;
  if (extra >= 0) {
    lua_pushinteger(L, extra);
    upvalues = 2;
  }
  lua_pushcclosure(L, f, upvalues);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

}  // namespace

double pattern_steps_log10(std::size_t n, std::string_view p, bool may_anchor) {
  const double positions = std::log10(static_cast<double>(n) + 1.0);
  std::size_t i = 0;
  bool anchored = false;
  if (may_anchor && !p.empty() && p[0] == '^') {
    anchored = true;
    i = 1;
  }
  double cost = anchored ? 0.0 : positions;  // the start positions
  int variable = 0, optional = 0;
  while (i < p.size()) {
    const char c = p[i];
    if (c == '(' || c == ')') {
      ++i;
      continue;
    }
    if (c == '%' && i + 1 < p.size()) {
      const char d = p[i + 1];
      if (d == 'b') {  // %bxy scans to the balancing y
        ++variable;
        i += 4;
        continue;
      }
      if (d >= '0' && d <= '9') {  // a back-reference compares a capture's length
        ++variable;
        i += 2;
        continue;
      }
      if (d == 'f') {  // %f[set]: one test per position; the set follows
        i += 2;
        if (i < p.size() && p[i] == '[') {
          ++i;
          if (i < p.size() && p[i] == '^') ++i;
          do {
            if (i < p.size() && p[i] == '%') ++i;
            ++i;
          } while (i < p.size() && p[i] != ']');
          ++i;
        }
        continue;
      }
      i += 2;  // an escaped single character or class
    } else if (c == '[') {
      ++i;
      if (i < p.size() && p[i] == '^') ++i;
      do {  // the first character is the set's own, even ']'
        if (i < p.size() && p[i] == '%') ++i;
        ++i;
      } while (i < p.size() && p[i] != ']');
      ++i;
    } else {
      ++i;
    }
    if (i < p.size() && (p[i] == '*' || p[i] == '+' || p[i] == '-')) {
      ++variable;
      ++i;
    } else if (i < p.size() && p[i] == '?') {
      ++optional;
      ++i;
    }
  }
  return cost + variable * positions + optional * std::log10(2.0);
}

void install_limits(lua_State* L) {
  lua_getglobal(L, "setmetatable");
  lua_pushcclosure(L, l_setmetatable, 1);
  lua_setglobal(L, "setmetatable");
  const char* const patterns[] = {"find", "match", "gmatch", "gsub"};
  for (int k = 0; k < 4; ++k) wrap(L, LUA_STRLIBNAME, patterns[k], l_pattern, k);
  wrap(L, LUA_STRLIBNAME, "rep", l_rep);
  wrap(L, LUA_STRLIBNAME, "format", call_original);
  wrap(L, LUA_TABLIBNAME, "move", l_move);
  wrap(L, LUA_TABLIBNAME, "concat", call_original);
  wrap(L, LUA_TABLIBNAME, "sort", call_original);
  wrap(L, LUA_UTF8LIBNAME, "char", call_original);
  wrap(L, LUA_COLIBNAME, "resume", l_run_coroutine);
  wrap(L, LUA_COLIBNAME, "close", l_run_coroutine);
  wrap(L, LUA_COLIBNAME, "wrap", l_wrap);
}

}  // namespace halogen::scripts
