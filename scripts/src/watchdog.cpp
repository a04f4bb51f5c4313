// See watchdog.h. Arming costs a lock and, only when the thread sleeps without a call, one
// notification: a tick of many short calls wakes the thread at most once per deadline.
#include "watchdog.h"

#include <lua.hpp>

namespace halogen::scripts {

Watchdog::Watchdog() : thread_([this] { run(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void Watchdog::arm(lua_State* L, Hook hook, Clock::time_point deadline) {
  bool notify = false;
  {
    std::lock_guard lock(mutex_);
    L_ = L;
    hook_ = hook;
    deadline_ = deadline;
    ++call_;
    notify = idle_;
  }
  if (notify) wake_.notify_one();
}

void Watchdog::disarm() {
  std::lock_guard lock(mutex_);
  L_ = nullptr;
}

std::uint64_t Watchdog::fired() const {
  std::lock_guard lock(mutex_);
  return fired_;
}

void Watchdog::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    if (L_ == nullptr) {
      idle_ = true;
      wake_.wait(lock);
      idle_ = false;
      continue;
    }
    const std::uint64_t call = call_;
    const Clock::time_point deadline = deadline_;
    wake_.wait_until(lock, deadline);
    // Still the same call, still running, and late: interrupt it. Under the lock, so disarm()
    // (and with it lua_close) cannot run while lua_sethook does.
    if (!stop_ && L_ != nullptr && call_ == call && Clock::now() >= deadline) {
      lua_sethook(L_, hook_, LUA_MASKCOUNT, 1);
      L_ = nullptr;  // done with this call: wait for the next
      ++fired_;
    }
  }
}

}  // namespace halogen::scripts
