// SchedulerCore: the state behind JobScheduler (workers, fiber pool, queues, sleep/wake) and
// the loops that worker threads and fibers run. Only scheduler.cpp includes it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "bounded_queue.h"
#include "fiber.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::jobs::detail {

struct WaitNode {
  WaitNode* next;
  Fiber* fiber;
  std::uint64_t target;
};

struct alignas(64) Worker {
  SchedulerCore* core = nullptr;
  std::uint32_t index = 0;
  Context ctx;               // the thread's own stack, where worker_loop runs
  Fiber* current = nullptr;  // fiber running on this worker, null while in worker_loop
  QueuedJob held;            // popped but not yet started (no fiber of its size was free)
  bool has_held = false;
  std::uint32_t job_budget = 0;  // > 0: run jobs before resuming fibers (queue-full yield)
  std::atomic<bool> exit_requested{false};
};

class SchedulerCore {
 public:
  explicit SchedulerCore(const SchedulerConfig& config);
  ~SchedulerCore();

  void run(std::span<const JobDecl> jobs, Counter& counter);
  JobStatus wait(Counter& counter, std::uint64_t target);
  JobStatus run_main(const JobDecl& root);
  std::uint32_t worker_count() const { return thread_count_; }
  std::uint32_t worker_index() const;
  bool in_job() const;

  [[noreturn]] void fiber_loop(Fiber* self);
  void handle_landing(const SwitchMessage& message);
  void leave_main();

 private:
  void worker_loop(Worker& worker);
  void resume(Worker& worker, Fiber* fiber);
  void leave_fiber(Worker& worker, Fiber* self, AfterSwitch action, void* arg);
  bool pop_job(QueuedJob& out);
  Fiber* acquire_fiber(StackSize size);
  void execute(const QueuedJob& job);
  void finish(Counter& counter);
  void wake_waiters(Counter& counter);
  void make_ready(Fiber* fiber);
  void wait_for_queue_space();
  void requeue(const QueuedJob& job);
  void wake(std::size_t count);
  void idle(Worker& worker);
  bool has_work(const Worker& worker) const;
  Worker* own_worker() const;  // this thread's worker if it belongs to this scheduler

  std::uint32_t thread_count_ = 1;
  bool pin_threads_ = false;
  std::unique_ptr<Worker[]> workers_;  // [0] is the run_main() slot
  std::vector<std::thread> threads_;
  std::unique_ptr<Fiber[]> fibers_;
  std::uint32_t fiber_count_ = 0;
  std::unique_ptr<BoundedQueue<Fiber*>> free_fibers_[kStackSizeCount];
  std::unique_ptr<BoundedQueue<Fiber*>> ready_;  // fibers whose wait is over
  std::unique_ptr<BoundedQueue<QueuedJob>> queues_[kPriorityCount];

  std::mutex sleep_mutex_;
  std::condition_variable sleep_cv_;
  std::uint64_t wake_epoch_ = 0;  // guarded by sleep_mutex_
  std::atomic<std::uint32_t> sleepers_{0};

  std::atomic<bool> main_busy_{false};
  std::atomic<bool> warned_pool_exhausted_{false};
  char main_message_[Counter::kMessageCapacity] = {};
};

}  // namespace halogen::jobs::detail
