// Counter: the one synchronisation object of the job system. run() adds the batch size,
// each finished job subtracts one, wait() parks the calling fiber until value <= target.
// It also keeps the first error of any job run under it. Owned by whoever submits.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "halogen/spu_jobs/detail/spin_lock.h"

namespace halogen::jobs {

namespace detail {
class SchedulerCore;
struct WaitNode;  // lives on the parked fiber's stack: waiting allocates nothing
}  // namespace detail

class Counter {
 public:
  static constexpr std::size_t kMessageCapacity = 192;

  Counter() = default;
  Counter(const Counter&) = delete;
  Counter& operator=(const Counter&) = delete;
  // A job that just dropped the counter to its target may still be inside finish() while the
  // waiter already returned; wait for it so stack-allocated counters are safe to destroy.
  ~Counter() {
    while (visitors_.load(std::memory_order_acquire) != 0) detail::cpu_relax();
  }

  // Jobs still pending under this counter.
  std::uint64_t value() const { return state_.load(std::memory_order_acquire) & kValueMask; }

  bool failed() const { return failed_.load(std::memory_order_acquire); }
  // First failure recorded, "" if none. Stable until reset() or destruction.
  const char* error_message() const { return failed() ? message_ : ""; }

  // Records a failure; only the first one is kept (later ones are counted, not stored).
  // The scheduler calls it for exceptions escaping jobs; jobs may call it directly too.
  void fail(const char* message);

  // Clears the error for reuse next frame. Precondition: no jobs in flight, no waiters.
  void reset();

 private:
  friend class detail::SchedulerCore;
  // Value and "someone is parked" share one word, so a single RMW on the finishing side
  // tells it whether it must take the wait-list lock (the common case does not).
  static constexpr std::uint64_t kWaitersBit = std::uint64_t{1} << 63;
  static constexpr std::uint64_t kValueMask = kWaitersBit - 1;

  std::atomic<std::uint64_t> state_{0};
  std::atomic<std::uint32_t> visitors_{0};  // finishers still touching this counter
  std::atomic<bool> failed_{false};
  detail::SpinLock lock_;                  // guards waiters_ and message_
  detail::WaitNode* waiters_ = nullptr;
  char message_[kMessageCapacity] = {};
};

inline void Counter::fail(const char* message) {
  lock_.lock();
  if (!failed_.load(std::memory_order_relaxed)) {
    std::size_t i = 0;
    for (; message && message[i] != '\0' && i + 1 < kMessageCapacity; ++i) message_[i] = message[i];
    message_[i] = '\0';
    failed_.store(true, std::memory_order_release);
  }
  lock_.unlock();
}

inline void Counter::reset() {
  lock_.lock();
  failed_.store(false, std::memory_order_relaxed);
  message_[0] = '\0';
  lock_.unlock();
}

}  // namespace halogen::jobs
