// SystemExecutor: how the Scheduler gets its tasks run. The ECS owns no threads; gameplay/
// implements this on the fiber job system, tests and tools use SerialExecutor or a thread pool.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>

namespace halogen::ecs {

// One runnable unit (a system for one frame). Trivially copyable; the Scheduler keeps what it
// points to alive until the frame's wait() returns.
struct Task {
  void (*fn)(void* context, std::uint32_t index) noexcept;
  void* context;
  std::uint32_t index;

  void operator()() const noexcept { fn(context, index); }
};

class SystemExecutor {
 public:
  virtual ~SystemExecutor() = default;

  // Run every task in `ready` exactly once, in any order and on any thread, possibly
  // concurrently. Called by the Scheduler's thread and, as dependencies resolve, from inside
  // running tasks: must be thread-safe and must not run the tasks inline recursively
  // (queue them). `ready` is only valid during the call; copy the tasks.
  virtual void submit(std::span<const Task> ready) = 0;

  // Return once `remaining` is zero. The Scheduler decrements it as tasks finish and calls
  // remaining.notify_all() when it reaches zero. May run queued tasks meanwhile (a serial or
  // fiber executor must; a thread pool may just block).
  virtual void wait(const std::atomic<std::uint32_t>& remaining) = 0;
};

}  // namespace halogen::ecs
