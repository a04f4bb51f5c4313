// The bounds on what one call of a library function may cost, installed over the standard
// libraries when a script's state opens (lua_state.cpp, setup): Lua's own count hook never
// sees inside a C function, so the costly ones are wrapped. Limits are in docs/scripts.md
// ("Deadline and limits") and docs/SECURITY.md.
#pragma once

#include <cstddef>
#include <string_view>

struct lua_State;

namespace halogen::scripts {

// The most steps Lua's backtracking pattern matcher may be asked for by one call of
// string.find, match, gmatch or gsub (an upper bound computed from the pattern and the
// subject's length before the call, pattern_steps_log10).
inline constexpr double kMaxPatternStepsLog10 = 7.0;

// log10 of an upper bound on the matcher's steps for `pattern` on a subject of n bytes: every
// start position (unless anchored) times, for each variable-length item (x*, x+, x-, %bxy, a
// back-reference %1-%9), every position it can stop at, times 2 for each x?. Malformed
// patterns get some bound; the matcher itself reports them.
double pattern_steps_log10(std::size_t n, std::string_view pattern, bool may_anchor);

// Replaces setmetatable (refuses __gc: Lua runs finalizers with hooks off, so neither the
// budget nor the deadline could stop one), string.find/match/gmatch/gsub (pattern bound),
// string.rep and table.move (sizes), and wraps table.concat, table.sort, string.format and
// utf8.char with a deadline check, and wraps coroutine.resume, close and wrap so that every
// coroutine step is paid before it runs (lua_state.h, before_coroutine_runs). Runs inside the
// protected setup call.
void install_limits(lua_State* L);

}  // namespace halogen::scripts
