// SpinLock: the tiny lock guarding a Counter's wait list. A fiber may take it and the worker
// context of the same thread releases it after the fiber's registers are saved, which rules
// out std::mutex (unlock must come from the owner) and any lock that can sleep.
#pragma once

#include <atomic>

namespace halogen::jobs::detail {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

class SpinLock {
 public:
  void lock() {
    for (;;) {
      if (!locked_.exchange(true, std::memory_order_acquire)) return;
      while (locked_.load(std::memory_order_relaxed)) cpu_relax();
    }
  }
  void unlock() { locked_.store(false, std::memory_order_release); }

 private:
  std::atomic<bool> locked_{false};
};

}  // namespace halogen::jobs::detail
