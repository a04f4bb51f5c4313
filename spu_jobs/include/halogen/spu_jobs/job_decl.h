// JobDecl: what a job is — a plain function pointer over a plain data pointer, plus how
// urgently and on which fiber stack size it runs. Built by callers of JobScheduler::run().
#pragma once

#include <cstdint>
#include <memory>

namespace halogen::jobs {

// Queues are drained High first. Fibers resumed from a wait go before any new job.
enum class Priority : std::uint8_t { High = 0, Normal = 1, Low = 2 };
inline constexpr int kPriorityCount = 3;

// Two fixed stack sizes keep the fiber pool preallocated; pick Large for deep call chains.
enum class StackSize : std::uint8_t { Small = 0, Large = 1 };
inline constexpr int kStackSizeCount = 2;

struct JobDecl {
  void (*fn)(void* data) = nullptr;
  void* data = nullptr;
  Priority priority = Priority::Normal;
  StackSize stack = StackSize::Small;
};

// Wraps a callable the caller keeps alive until the job's counter drops: stores only its
// address, so it never allocates. Rvalues are refused because they would dangle.
template <class F>
JobDecl job_from(F& callable, Priority priority = Priority::Normal,
                 StackSize stack = StackSize::Small) {
  return JobDecl{[](void* data) { (*static_cast<F*>(data))(); },
                 const_cast<void*>(static_cast<const void*>(std::addressof(callable))), priority,
                 stack};
}
template <class F>
JobDecl job_from(const F&&, Priority = Priority::Normal, StackSize = StackSize::Small) = delete;

}  // namespace halogen::jobs
