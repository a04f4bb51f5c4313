// The sandbox around one script's lua_State: the capped allocator, the instruction-count hook
// and the wall-clock deadline, the message handler that records line and traceback, the
// libraries a script may use (with the bounds of lua_limits.h), and
// the protected calls through which the host does everything it does in a state (so that no
// Lua error, not even running out of memory, can happen outside lua_pcall and abort).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "halogen/scripts/script_host.h"
#include "script_state.h"

struct lua_State;

namespace halogen::scripts {

struct CallResult {
  bool ok = true;
  ErrorKind kind = ErrorKind::runtime;
  int line = 0;
  std::string message;
  std::string traceback;
};

// A new state for `s` (s.L): base without dofile/loadfile/load, string, table, math with the
// script's random source, utf8, coroutine; the halogen API (lua_api.cpp); the count hook.
CallResult open_state(Script& s);
void close_state(Script& s);

// Compiles `source` as text (binary chunks are refused) and runs it.
CallResult run_chunk(Script& s, std::string_view source);

// Runs body(L) with the light userdata `data` as its only argument, protected, with a fresh
// instruction budget. `body` pushes arguments and lua_calls the script's function.
using Body = int (*)(lua_State* L);
CallResult invoke(Script& s, Body body, const void* data);

Script& script_of(lua_State* L);

// Raises the deadline error when the current call is past ScriptConfig::call_deadline (and
// arms the hook so that every later instruction fails too). The bounded C functions call it
// (lua_limits.cpp): a loop of costly C calls is stopped within one of them.
void check_deadline(lua_State* L);

// Coroutines and the budget (docs/scripts.md, "Instruction budget"). Lua counts each thread's
// instructions on its own and never reports a count a thread has not reached when it yields,
// ends or is closed; so the main thread is charged after each step it runs (budget_step), and a
// coroutine before each step: every resume or close first pays kCoroutineFirstStep, and each
// next step of the same resume is twice the last, up to budget_step. lua_limits.cpp wraps
// coroutine.resume, close and wrap with these two calls around the original.
inline constexpr std::uint64_t kCoroutineFirstStep = 16;
// Before `co` runs code (resumed or closed from L): pays its first step and sets its hook; raises
// the limit's error in L when the call is past the budget, the deadline or the memory cap.
void before_coroutine_runs(lua_State* L, lua_State* co);
// After: raises the limit's error in L (sticky) when the coroutine ran into one.
void after_coroutine_ran(lua_State* L);
// Raises in L the error of the limit the call is past (and makes every later instruction fail).
[[noreturn]] void fail_past_limit(lua_State* L);

// Line number in a message "source:LINE: text" (0 if there is none).
int line_of_message(std::string_view message);

}  // namespace halogen::scripts
