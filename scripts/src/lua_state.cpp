// See lua_state.h. Everything here runs on the script system's one job.
#include "lua_state.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include <lua.hpp>

#include "lua_api.h"
#include "lua_limits.h"

namespace halogen::scripts {
namespace {

// --- the capped allocator -------------------------------------------------------------------

// "source:line" of every Lua frame, outermost last, read without allocating from the state.
// Safe here in Lua 5.4.0-5.4.4: lua_getstack/lua_getinfo("Sln") only read the CallInfo chain,
// and those releases allocate a new stack before they move any pointer into it. 5.4.5 turns
// stack pointers into offsets around the reallocation, so there the walk is skipped.
void capture_where(Memory& m) {
#if LUA_VERSION_RELEASE_NUM <= 50404
  lua_Debug ar;
  m.where.clear();
  m.where_line = 0;
  m.traceback = "stack traceback:";
  for (int level = 0; level < 16 && lua_getstack(m.L, level, &ar); ++level) {
    if (lua_getinfo(m.L, "Sln", &ar) == 0) break;
    char frame[2 * LUA_IDSIZE + 96];
    char where[LUA_IDSIZE + 16];
    if (ar.currentline > 0)
      std::snprintf(where, sizeof where, "%s:%d:", ar.short_src, ar.currentline);
    else
      std::snprintf(where, sizeof where, "%s:", ar.short_src);
    // The wording of luaL_traceback.
    if (ar.name != nullptr && ar.namewhat[0] != '\0')
      std::snprintf(frame, sizeof frame, "\n\t%s in %s '%s'", where, ar.namewhat, ar.name);
    else if (ar.what[0] == 'm')
      std::snprintf(frame, sizeof frame, "\n\t%s in main chunk", where);
    else if (ar.what[0] == 'C')
      std::snprintf(frame, sizeof frame, "\n\t%s in ?", where);
    else
      std::snprintf(frame, sizeof frame, "\n\t%s in function <%s:%d>", where, ar.short_src, ar.linedefined);
    if (ar.currentline > 0 && m.where.empty()) {
      m.where = std::string(ar.short_src) + ":" + std::to_string(ar.currentline);
      m.where_line = ar.currentline;
    }
    m.traceback += frame;
  }
#else
  m.where = "?";
  m.traceback = "stack traceback: (not available for memory errors with this Lua release)";
#endif
}

void count_hook(lua_State* L, lua_Debug* ar);

void* allocate(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  Memory& m = *static_cast<Memory*>(ud);
  if (ptr == nullptr) osize = 0;  // osize then says what kind of object is being made
  if (nsize == 0) {
    std::free(ptr);
    m.used -= osize;
    return nullptr;
  }
  if (nsize > osize && m.used - osize + nsize > m.limit) {
    // Lua answers a refusal with an emergency collection and asks again; only the second "no"
    // to the same request raises "not enough memory". From then on the state is finished:
    // the count hook fails every instruction, so the script cannot pcall its way past it.
    const bool repeated = m.refused_ptr == ptr && m.refused_osize == osize && m.refused_nsize == nsize;
    m.refused_ptr = ptr;
    m.refused_osize = osize;
    m.refused_nsize = nsize;
    if (m.L != nullptr) {
      try {
        if (!m.refused) capture_where(m);
      } catch (...) {  // the C++ heap is not the capped one; if even it fails, report without
      }
      if (repeated && !m.refused) {
        m.refused = true;
        lua_sethook(m.L, count_hook, LUA_MASKCOUNT, 1);  // documented as safe at any time
      }
    }
    return nullptr;
  }
  void* p = std::realloc(ptr, nsize);
  if (p == nullptr) return nsize <= osize ? ptr : nullptr;  // Lua needs shrinking to succeed
  m.used = m.used - osize + nsize;
  return p;
}

// --- instruction budget and deadline -----------------------------------------------------

bool past_deadline(const Script& s) { return s.has_deadline && std::chrono::steady_clock::now() >= s.deadline; }

long long deadline_ms(const Script& s) { return static_cast<long long>(s.host->config.call_deadline.count()); }

// Raises the error of the limit `s` is past, after `where` ("source:line: " or "").
[[noreturn]] void raise_limit(lua_State* L, const Script& s, const char* where) {
  if (s.memory.refused)
    lua_pushfstring(L, "%smemory cap of %I bytes reached", where, static_cast<lua_Integer>(s.memory.limit));
  else if (s.over_deadline)
    lua_pushfstring(L, "%sdeadline of %I ms exceeded", where, static_cast<lua_Integer>(deadline_ms(s)));
  else
    lua_pushfstring(L, "%sinstruction budget of %I exceeded", where, static_cast<lua_Integer>(s.budget));
  lua_error(L);
  std::abort();  // lua_error does not return
}

// Pays for the next step of coroutine `co` (`wanted` instructions, or fewer) before it runs and
// sets co's hook to fire when the step is used up; false (and over_budget) when the budget has
// nothing left. Lua counts each thread's instructions on its own, and a count it has not reached
// when the thread yields, ends or is closed is never reported, so a coroutine's steps are
// charged when they begin, not when they end: what a coroutine runs never exceeds what it paid
// (docs/scripts.md).
// A resume's steps start at kCoroutineFirstStep and double up to the main thread's step, so a
// short resume pays little more than it runs and a long one calls the hook as rarely as the main
// thread does: a resume that runs r instructions pays at least r and at most 2r + 16.
bool pay_coroutine_step(Script& s, lua_State* co, std::uint64_t wanted) {
  if (s.instructions >= s.budget) {
    s.over_budget = true;
    return false;
  }
  const std::uint64_t step = std::min({wanted, s.budget_step, s.budget - s.instructions});
  s.instructions += step;
  lua_sethook(co, count_hook, LUA_MASKCOUNT, static_cast<int>(step));
  return true;
}

void count_hook(lua_State* L, lua_Debug* ar) {
  Script& s = script_of(L);
  if (!s.over_budget && !s.memory.refused && !s.over_deadline) {
    if (past_deadline(s)) {
      s.over_deadline = true;
    } else if (L != s.L) {  // a coroutine: the step that ended was paid when it began
      if (pay_coroutine_step(s, L, 2 * static_cast<std::uint64_t>(lua_gethookcount(L)))) return;
    } else {
      // The main thread is charged after its steps: the hook runs before instruction number
      // `instructions` of the call (its own steps and what coroutines paid). It may run while
      // that number is within the budget; near the end the step shrinks so that the last call
      // lands on instruction budget + 1 exactly.
      s.instructions += static_cast<std::uint64_t>(lua_gethookcount(L));
      if (s.instructions <= s.budget) {
        const std::uint64_t next = std::min(s.budget_step, s.budget - s.instructions + 1);
        if (next != static_cast<std::uint64_t>(lua_gethookcount(L)))
          lua_sethook(L, count_hook, LUA_MASKCOUNT, static_cast<int>(next));
        return;
      }
      s.over_budget = true;
    }
  }
  // From now on every instruction of this thread fails: a pcall inside the script catches the
  // error once, and the next instruction raises it again.
  lua_sethook(L, count_hook, LUA_MASKCOUNT, 1);
  lua_getinfo(L, "Sl", ar);
  raise_limit(L, s, lua_pushfstring(L, "%s:%d: ", ar->short_src, ar->currentline));
}

// --- errors ----------------------------------------------------------------------------------

// Runs where the error happened, before the stack unwinds: records the innermost line of the
// script's own code and answers the message with luaL_traceback appended.
int message_handler(lua_State* L) {
  Script& s = script_of(L);
  const char* msg = lua_tostring(L, 1);
  if (msg == nullptr) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
      msg = lua_tostring(L, -1);
    else
      msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar); ++level) {
    lua_getinfo(L, "Sl", &ar);
    if (ar.currentline > 0) {
      s.error_line = ar.currentline;
      break;
    }
  }
  luaL_traceback(L, L, msg, 1);
  return 1;
}

int panic(lua_State* L) {
  // Unreachable by design (every entry into a state is protected); say so loudly if not.
  std::fprintf(stderr, "halogen::scripts: unprotected Lua error: %s\n", lua_tostring(L, -1));
  return 0;
}

CallResult failure(Script& s, int status, std::string_view text) {
  CallResult r;
  r.ok = false;
  const std::size_t split = text.find("\nstack traceback:");
  r.message = std::string(text.substr(0, split));
  if (split != std::string_view::npos) r.traceback = std::string(text.substr(split + 1));
  r.line = s.error_line != 0 ? s.error_line : line_of_message(r.message);
  if (status == LUA_ERRMEM || s.memory.refused) {
    r.kind = ErrorKind::memory;
    r.message = "memory cap of " + std::to_string(s.memory.limit) + " bytes reached" +
                (s.memory.where.empty() ? std::string() : " at " + s.memory.where) + " (" + r.message + ")";
    if (s.memory.where_line != 0) r.line = s.memory.where_line;
    if (r.traceback.empty()) r.traceback = s.memory.traceback;
  } else if (s.over_deadline) {
    r.kind = ErrorKind::deadline;
  } else if (s.over_budget) {
    r.kind = ErrorKind::budget;
  } else if (status == LUA_ERRERR) {
    r.message = "error while handling an error: " + r.message;
  }
  return r;
}

// The function and its nargs arguments are on top of the stack.
CallResult call_function(Script& s, int nargs) {
  lua_State* L = s.L;
  const int base = lua_gettop(L) - nargs;
  lua_pushcfunction(L, message_handler);  // a light C function: pushing it allocates nothing
  lua_insert(L, base);
  s.instructions = 0;
  s.over_budget = false;
  s.over_deadline = false;
  s.error_line = 0;
  lua_sethook(L, count_hook, LUA_MASKCOUNT, static_cast<int>(s.budget_step));
  const std::chrono::milliseconds limit = s.host->config.call_deadline;
  s.has_deadline = limit.count() > 0;
  if (s.has_deadline) {
    s.deadline = std::chrono::steady_clock::now() + limit;
    s.host->watchdog.arm(L, count_hook, s.deadline);
  }
  const int status = lua_pcall(L, nargs, 0, base);
  if (s.has_deadline) s.host->watchdog.disarm();
  if (status == LUA_OK && !s.memory.refused) {
    lua_settop(L, base - 1);
    return {};
  }
  size_t len = 0;
  const char* text = lua_tolstring(L, -1, &len);
  std::string copy = text != nullptr ? std::string(text, len) : std::string("memory cap reached");
  lua_settop(L, base - 1);
  return failure(s, status, copy);
}

// --- libraries -----------------------------------------------------------------------------

// math.random with Lua 5.4's contract, on the script's own generator.
int random(lua_State* L) {
  Rng& rng = script_of(L).rng;
  lua_Integer low = 1, up;
  switch (lua_gettop(L)) {
    case 0:
      lua_pushnumber(L, rng.uniform());
      return 1;
    case 1:
      up = luaL_checkinteger(L, 1);
      if (up == 0) {  // the whole integer range
        lua_pushinteger(L, static_cast<lua_Integer>(rng.next()));
        return 1;
      }
      break;
    case 2:
      low = luaL_checkinteger(L, 1);
      up = luaL_checkinteger(L, 2);
      break;
    default:
      return luaL_error(L, "wrong number of arguments");
  }
  luaL_argcheck(L, low <= up, lua_gettop(L), "interval is empty");
  const auto span = static_cast<std::uint64_t>(up) - static_cast<std::uint64_t>(low);
  lua_pushinteger(L, static_cast<lua_Integer>(static_cast<std::uint64_t>(low) + rng.below_or_equal(span)));
  return 1;
}

// math.randomseed(n): a script may restart its sequence, deterministically. Without an
// argument it goes back to its own seed (Lua would read the clock).
int randomseed(lua_State* L) {
  Script& s = script_of(L);
  if (lua_isnoneornil(L, 1))
    s.rng.seed(s.seed);
  else
    s.rng.seed(static_cast<std::uint64_t>(luaL_checkinteger(L, 1)));
  return 0;
}

// pairs(t) in a canonical order. Lua 5.4 seeds its string hashes per state from the clock and
// addresses, so its own pairs() order changes from run to run; a script whose effects follow
// that order (one spawn per key, say) would make replays diverge. Keys come booleans first
// (false, true), then numbers ascending, then strings bytewise; other keys (tables, functions)
// last, in next() order (unspecified: their hashes are addresses). A __pairs metamethod is
// honoured. Keys cleared during the loop are skipped, as with next().
enum class KeyRank : int { boolean, number, string, other };

struct Key {
  KeyRank rank;
  bool boolean = false;
  bool is_integer = false;
  lua_Integer integer = 0;
  lua_Number number = 0;
  std::string_view text;
  int slot = 0;  // in the key table, which also keeps the strings alive
};

bool key_less(const Key& a, const Key& b) {
  if (a.rank != b.rank) return a.rank < b.rank;
  switch (a.rank) {
    case KeyRank::boolean: return a.boolean < b.boolean;
    case KeyRank::number:
      if (a.is_integer && b.is_integer) return a.integer < b.integer;
      return (a.is_integer ? lua_Number(a.integer) : a.number) < (b.is_integer ? lua_Number(b.integer) : b.number);
    case KeyRank::string: return a.text < b.text;
    case KeyRank::other: return a.slot < b.slot;
  }
  return false;
}

int ordered_next(lua_State* L) {
  // upvalue 1: the sorted keys; upvalue 2: the position reached.
  lua_Integer at = lua_tointeger(L, lua_upvalueindex(2));
  for (;;) {
    ++at;
    if (lua_rawgeti(L, lua_upvalueindex(1), at) == LUA_TNIL) return 0;  // done
    lua_pushvalue(L, -1);
    if (lua_rawget(L, 1) != LUA_TNIL) break;  // still in the table
    lua_pop(L, 2);
  }
  lua_pushinteger(L, at);
  lua_replace(L, lua_upvalueindex(2));
  return 2;  // key, value
}

int ordered_pairs(lua_State* L) {
  check_deadline(L);  // before the vector below exists: the previous calls' cost is charged here
  luaL_checkany(L, 1);
  if (luaL_getmetafield(L, 1, "__pairs") != LUA_TNIL) {
    lua_pushvalue(L, 1);
    lua_call(L, 1, 3);
    return 3;
  }
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_newtable(L);  // the keys in next() order, then sorted into a second table
  const int unsorted = lua_gettop(L);
  std::vector<Key> keys;
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    lua_pop(L, 1);
    Key k{KeyRank::other};
    switch (lua_type(L, -1)) {
      case LUA_TBOOLEAN: k.rank = KeyRank::boolean, k.boolean = lua_toboolean(L, -1); break;
      case LUA_TNUMBER:
        k.rank = KeyRank::number;
        k.is_integer = lua_isinteger(L, -1);
        if (k.is_integer) k.integer = lua_tointeger(L, -1);
        else k.number = lua_tonumber(L, -1);
        break;
      case LUA_TSTRING: {
        std::size_t n = 0;
        const char* p = lua_tolstring(L, -1, &n);  // a string key: no conversion happens
        k.rank = KeyRank::string, k.text = std::string_view(p, n);
        break;
      }
      default: break;
    }
    k.slot = static_cast<int>(keys.size()) + 1;
    lua_pushvalue(L, -1);
    lua_rawseti(L, unsorted, k.slot);
    keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end(), key_less);
  lua_createtable(L, static_cast<int>(keys.size()), 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    lua_rawgeti(L, unsorted, keys[i].slot);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i) + 1);
  }
  lua_pushinteger(L, 0);
  lua_pushcclosure(L, ordered_next, 2);
  lua_pushvalue(L, 1);
  lua_pushnil(L);
  return 3;
}

int setup(lua_State* L) {
  const luaL_Reg libs[] = {{LUA_GNAME, luaopen_base},      {LUA_STRLIBNAME, luaopen_string},
                           {LUA_TABLIBNAME, luaopen_table}, {LUA_MATHLIBNAME, luaopen_math},
                           {LUA_UTF8LIBNAME, luaopen_utf8}, {LUA_COLIBNAME, luaopen_coroutine}};
  for (const luaL_Reg& lib : libs) {
    luaL_requiref(L, lib.name, lib.func, 1);
    lua_pop(L, 1);
  }
  // No way to load code or reach files: io, os, package, debug are never opened.
  for (const char* name : {"dofile", "loadfile", "load", "require"}) {
    lua_pushnil(L);
    lua_setglobal(L, name);
  }
  lua_pushcfunction(L, ordered_pairs);
  lua_setglobal(L, "pairs");
  lua_getglobal(L, LUA_MATHLIBNAME);
  lua_pushcfunction(L, random);
  lua_setfield(L, -2, "random");
  lua_pushcfunction(L, randomseed);
  lua_setfield(L, -2, "randomseed");
  lua_pop(L, 1);
  install_limits(L);
  install_api(L);
  return 0;
}

}  // namespace

Script& script_of(lua_State* L) { return **static_cast<Script**>(lua_getextraspace(L)); }

void check_deadline(lua_State* L) {
  Script& s = script_of(L);
  if (!s.over_deadline && !past_deadline(s)) return;
  s.over_deadline = true;
  lua_sethook(L, count_hook, LUA_MASKCOUNT, 1);  // every later instruction fails too
  luaL_error(L, "deadline of %I ms exceeded", static_cast<lua_Integer>(deadline_ms(s)));
}

void before_coroutine_runs(lua_State* L, lua_State* co) {
  Script& s = script_of(L);
  // The main thread is charged after its steps, so its count must not be reset (its partial step
  // would go uncharged); resuming it fails anyway ("cannot resume non-suspended coroutine").
  if (co == nullptr || co == s.L) return;
  if (!s.over_budget && !s.memory.refused && !s.over_deadline && past_deadline(s)) s.over_deadline = true;
  if (s.over_budget || s.memory.refused || s.over_deadline || !pay_coroutine_step(s, co, kCoroutineFirstStep))
    fail_past_limit(L);
}

void after_coroutine_ran(lua_State* L) {
  const Script& s = script_of(L);
  if (s.over_budget || s.memory.refused || s.over_deadline) fail_past_limit(L);
}

void fail_past_limit(lua_State* L) {
  lua_sethook(L, count_hook, LUA_MASKCOUNT, 1);  // sticky: every later instruction fails too
  luaL_where(L, 1);
  raise_limit(L, script_of(L), lua_tostring(L, -1));
}

int line_of_message(std::string_view message) {
  // "source:LINE: ..."; the source may itself contain ':' (never followed by digits and ':').
  for (std::size_t i = message.find(':'); i != std::string_view::npos; i = message.find(':', i + 1)) {
    std::size_t j = i + 1;
    int line = 0;
    while (j < message.size() && message[j] >= '0' && message[j] <= '9') line = line * 10 + (message[j++] - '0');
    if (j > i + 1 && j < message.size() && message[j] == ':') return line;
  }
  return 0;
}

CallResult open_state(Script& s) {
  s.memory = Memory{};
  s.memory.limit = s.host->config.memory_limit;
  s.budget = std::max<std::uint64_t>(s.host->config.instruction_budget, 1);
  s.budget_step = s.host->config.count_every_instruction ? 1 : std::min<std::uint64_t>(s.budget, 1000);
  s.rng.seed(s.seed);
  s.timers.clear();
  s.next_timer = 1;
  lua_State* L = lua_newstate(allocate, &s.memory);
  if (L == nullptr) {
    CallResult r;
    r.ok = false;
    r.kind = ErrorKind::memory;
    r.message = "memory cap of " + std::to_string(s.memory.limit) + " bytes is too small for a Lua state";
    return r;
  }
  *static_cast<Script**>(lua_getextraspace(L)) = &s;  // coroutines inherit a copy
  lua_atpanic(L, panic);
  s.L = L;
  s.memory.L = L;
  lua_pushcfunction(L, setup);
  CallResult r = call_function(s, 0);
  if (!r.ok) close_state(s);
  return r;
}

void close_state(Script& s) {
  if (s.L != nullptr) lua_close(s.L);
  s.L = nullptr;
  s.memory.L = nullptr;
  s.timers.clear();
}

CallResult run_chunk(Script& s, std::string_view source) {
  const std::string chunkname = "@" + s.path;
  s.error_line = 0;
  const int status = luaL_loadbufferx(s.L, source.data(), source.size(), chunkname.c_str(), "t");
  if (status != LUA_OK) {
    size_t len = 0;
    const char* text = lua_tolstring(s.L, -1, &len);
    const std::string copy = text != nullptr ? std::string(text, len) : std::string("cannot compile");
    lua_pop(s.L, 1);
    CallResult r = failure(s, status, copy);
    if (status == LUA_ERRSYNTAX) r.kind = ErrorKind::syntax;
    return r;
  }
  return call_function(s, 0);
}

CallResult invoke(Script& s, Body body, const void* data) {
  lua_pushcfunction(s.L, body);
  lua_pushlightuserdata(s.L, const_cast<void*>(data));  // body only reads it
  return call_function(s, 1);
}

}  // namespace halogen::scripts
