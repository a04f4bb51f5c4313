// Watchdog: the thread that enforces a script call's wall-clock deadline from outside. The
// script system arms it around every protected call into a lua_State (lua_state.cpp); when a
// call is still running at its deadline, the watchdog sets the count hook to fire at the next
// instruction (lua_sethook, the one Lua call documented as safe from another thread), and the
// hook raises the deadline error. The count hook also reads the clock itself every budget step;
// the watchdog closes the gap of a long C call followed by up to one step of instructions.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

struct lua_State;
struct lua_Debug;

namespace halogen::scripts {

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;
  using Hook = void (*)(lua_State*, lua_Debug*);

  Watchdog();
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  // The call into L that runs from now until disarm() must end by `deadline`.
  void arm(lua_State* L, Hook hook, Clock::time_point deadline);
  // The call ended: from here on the watchdog never touches L (it may be closed).
  void disarm();
  // Calls the watchdog interrupted (for tests and logs).
  std::uint64_t fired() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  lua_State* L_ = nullptr;  // the call in flight, or null
  Hook hook_ = nullptr;
  Clock::time_point deadline_{};
  std::uint64_t call_ = 0;  // numbers the calls, so a wake-up for an old call does nothing
  std::uint64_t fired_ = 0;
  bool idle_ = false;  // the thread waits for a call (not for a deadline)
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace halogen::scripts
