// JobScheduler and its core: worker threads pull jobs from per-priority queues and run them
// on pooled fibers; a fiber that waits parks itself on the counter's wait list and the
// worker moves on. Nothing here allocates after construction.
#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "scheduler_core.h"

namespace halogen::jobs {

namespace bc = boost::context::detail;

namespace detail {

namespace {

constexpr int kIdleSpins = 2000;
constexpr std::uint32_t kQueueFullJobBudget = 256;
constexpr std::uint32_t kMaxThreads = 256;

#if defined(HALOGEN_SANITIZE_ADDRESS)
constexpr std::size_t kStackScale = 4;  // redzones make frames several times larger
#elif defined(HALOGEN_SANITIZE_THREAD) || defined(HALOGEN_SANITIZE_UNDEFINED)
constexpr std::size_t kStackScale = 2;
#else
constexpr std::size_t kStackScale = 1;
#endif

thread_local Worker* t_worker = nullptr;

// A fiber can leave a wait on a different thread than it entered, so the thread-local must be
// re-read after every switch; keeping the read out of line stops the compiler from caching
// the TLS address across jump_fcontext.
#if defined(__clang__)
__attribute__((noinline))
#else
__attribute__((noinline, noipa))
#endif
Worker* this_worker() {
  return t_worker;
}

#if defined(__clang__)
__attribute__((noinline))
#else
__attribute__((noinline, noipa))
#endif
void set_this_worker(Worker* worker) {
  t_worker = worker;
}

// Misuse: assert in debug builds, an error value in release builds.
JobStatus misuse(JobError error, const char* what) {
#if !defined(NDEBUG)
  std::fprintf(stderr, "halogen::jobs misuse (%d): %s\n", static_cast<int>(error), what);
  std::abort();
#else
  return JobStatus{error, what};
#endif
}

void fiber_entry(bc::transfer_t transfer) {
  const SwitchMessage& message = land_in_new_fiber(transfer);
  Fiber* self = message.to_fiber;
  self->core->handle_landing(message);
  self->core->fiber_loop(self);
}

// Worker i on CPU i (mod the CPUs we may use): a woken worker stays on its own core instead of
// being placed next to its waker, which on a busy machine makes both share one core.
void pin_this_thread(std::uint32_t index) {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return;
  const int count = CPU_COUNT(&allowed);
  if (count <= 1) return;
  int target = static_cast<int>(index % static_cast<std::uint32_t>(count));
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &allowed)) continue;
    if (target-- == 0) {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(cpu, &one);
      pthread_setaffinity_np(pthread_self(), sizeof(one), &one);
      return;
    }
  }
}

struct RootJob {
  JobDecl decl;
  SchedulerCore* core;
};

void run_root_job(void* data) {
  auto& root = *static_cast<RootJob*>(data);
  // Lets the main thread go even when the root throws.
  struct LeaveMain {
    SchedulerCore* core;
    ~LeaveMain() { core->leave_main(); }
  } leave{root.core};
  root.decl.fn(root.decl.data);
}

}  // namespace

SchedulerCore::SchedulerCore(const SchedulerConfig& config) {
  std::uint32_t threads = config.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  thread_count_ = std::min(threads, kMaxThreads);
  pin_threads_ = config.pin_threads;

  const std::uint32_t per_size[kStackSizeCount] = {std::max(1u, config.small_fibers),
                                                   std::max(1u, config.large_fibers)};
  const std::size_t stack_bytes[kStackSizeCount] = {config.small_stack_bytes * kStackScale,
                                                    config.large_stack_bytes * kStackScale};
  fiber_count_ = per_size[0] + per_size[1];
  fibers_ = std::make_unique<Fiber[]>(fiber_count_);
  ready_ = std::make_unique<BoundedQueue<Fiber*>>(fiber_count_);
  std::uint32_t next = 0;
  for (int size = 0; size < kStackSizeCount; ++size) {
    free_fibers_[size] = std::make_unique<BoundedQueue<Fiber*>>(per_size[size]);
    for (std::uint32_t i = 0; i < per_size[size]; ++i, ++next) {
      Fiber& fiber = fibers_[next];
      fiber.core = this;
      fiber.stack_class = static_cast<StackSize>(size);
      if (!create_fiber(fiber, stack_bytes[size], &fiber_entry)) {
        std::fprintf(stderr, "halogen::jobs: cannot map a %zu-byte fiber stack\n", stack_bytes[size]);
        std::abort();
      }
      free_fibers_[size]->try_push(&fiber);
    }
  }
  for (auto& queue : queues_) queue = std::make_unique<BoundedQueue<QueuedJob>>(config.queue_capacity);

  workers_ = std::make_unique<Worker[]>(thread_count_);
  for (std::uint32_t i = 0; i < thread_count_; ++i) {
    workers_[i].core = this;
    workers_[i].index = i;
  }
  threads_.reserve(thread_count_ - 1);
  for (std::uint32_t i = 1; i < thread_count_; ++i) {
    threads_.emplace_back([this, i] {
      if (pin_threads_) pin_this_thread(i);
      worker_loop(workers_[i]);
    });
  }
}

SchedulerCore::~SchedulerCore() {
  for (std::uint32_t i = 1; i < thread_count_; ++i) {
    workers_[i].exit_requested.store(true, std::memory_order_release);
  }
  {
    std::lock_guard<std::mutex> lock(sleep_mutex_);
    ++wake_epoch_;
  }
  sleep_cv_.notify_all();
  for (auto& thread : threads_) thread.join();

  // Fibers missing from the pools are parked on counters nobody will finish: say so, since
  // their jobs are being dropped.
  std::uint32_t free_count = 0;
  for (auto& pool : free_fibers_) {
    Fiber* fiber = nullptr;
    while (pool->try_pop(fiber)) ++free_count;
  }
  if (free_count != fiber_count_) {
    std::fprintf(stderr, "halogen::jobs: scheduler destroyed with %u fibers still parked or running\n",
                 fiber_count_ - free_count);
  }
  for (std::uint32_t i = 0; i < fiber_count_; ++i) destroy_fiber(fibers_[i]);
}

Worker* SchedulerCore::own_worker() const {
  Worker* worker = this_worker();
  return worker && worker->core == this ? worker : nullptr;
}

std::uint32_t SchedulerCore::worker_index() const {
  const Worker* worker = own_worker();
  return worker ? worker->index : kNotAWorker;
}

bool SchedulerCore::in_job() const {
  const Worker* worker = own_worker();
  return worker && worker->current;
}

void SchedulerCore::run(std::span<const JobDecl> jobs, Counter& counter) {
  if (jobs.empty()) return;
  // Count first: a job may finish before the next one is even queued.
  counter.state_.fetch_add(jobs.size(), std::memory_order_relaxed);
  for (const JobDecl& decl : jobs) {
    const QueuedJob job{decl.fn, decl.data, &counter, decl.priority, decl.stack};
    BoundedQueue<QueuedJob>& queue = *queues_[static_cast<int>(decl.priority)];
    while (!queue.try_push(job)) wait_for_queue_space();
  }
  wake(jobs.size());
}

void SchedulerCore::wait_for_queue_space() {
  wake(thread_count_);
  Worker* worker = own_worker();
  if (worker && worker->current) {
    // Step aside so this worker drains the queue; we go to the ready queue meanwhile.
    Fiber* self = worker->current;
    handle_landing(switch_context(self->ctx, worker->ctx,
                                  SwitchMessage{nullptr, nullptr, AfterSwitch::ReadyFiber, self}));
  } else {
    std::this_thread::yield();
  }
}

JobStatus SchedulerCore::wait(Counter& counter, std::uint64_t target) {
  Worker* worker = own_worker();
  if (!worker || !worker->current) {
    return misuse(JobError::NotInJob,
                  "wait() outside a job of this scheduler (use run_main() to enter one)");
  }
  if ((counter.state_.load(std::memory_order_acquire) & Counter::kValueMask) > target) {
    Fiber* self = worker->current;
    WaitNode node{nullptr, self, target};
    counter.lock_.lock();
    // Flag and value in one RMW: either the last finisher sees the flag, or we see its value.
    const std::uint64_t before = counter.state_.fetch_or(Counter::kWaitersBit, std::memory_order_seq_cst);
    if ((before & Counter::kValueMask) > target) {
      node.next = counter.waiters_;
      counter.waiters_ = &node;
      // Whoever we switch to unlocks once our registers are saved; only then can a finisher
      // resume us.
      leave_fiber(*worker, self, AfterSwitch::UnlockCounter, &counter);
    } else {
      if (!counter.waiters_) counter.state_.fetch_and(~Counter::kWaitersBit, std::memory_order_relaxed);
      counter.lock_.unlock();
    }
  }
  if (counter.failed()) return JobStatus{JobError::JobThrew, counter.error_message()};
  return JobStatus{};
}

void SchedulerCore::finish(Counter& counter) {
  counter.visitors_.fetch_add(1, std::memory_order_relaxed);
  const std::uint64_t before = counter.state_.fetch_sub(1, std::memory_order_acq_rel);
  if (before & Counter::kWaitersBit) wake_waiters(counter);
  counter.visitors_.fetch_sub(1, std::memory_order_release);
}

void SchedulerCore::wake_waiters(Counter& counter) {
  WaitNode* wake_list = nullptr;
  counter.lock_.lock();
  // Acquire: we may see a later finisher's decrement (it then finds nobody left to wake), and
  // the waiters we resume must see that finisher's writes too.
  const std::uint64_t value = counter.state_.load(std::memory_order_acquire) & Counter::kValueMask;
  for (WaitNode** link = &counter.waiters_; *link;) {
    WaitNode* node = *link;
    if (value <= node->target) {
      *link = node->next;
      node->next = wake_list;
      wake_list = node;
    } else {
      link = &node->next;
    }
  }
  if (!counter.waiters_) counter.state_.fetch_and(~Counter::kWaitersBit, std::memory_order_relaxed);
  counter.lock_.unlock();
  // A node lives on its fiber's stack: read it fully before that fiber can run again.
  while (wake_list) {
    WaitNode* next = wake_list->next;
    make_ready(wake_list->fiber);
    wake_list = next;
  }
}

void SchedulerCore::make_ready(Fiber* fiber) {
  // Cannot fail: the ready queue holds every fiber at once.
  while (!ready_->try_push(fiber)) cpu_relax();
  wake(1);
}

void SchedulerCore::execute(const QueuedJob& job) {
  try {
    job.fn(job.data);
  } catch (const std::exception& e) {
    job.counter->fail(e.what());
  } catch (...) {
    job.counter->fail("job threw a non-std exception");
  }
  finish(*job.counter);
}

bool SchedulerCore::pop_job(QueuedJob& out) {
  for (auto& queue : queues_) {
    if (queue->try_pop(out)) return true;
  }
  return false;
}

Fiber* SchedulerCore::acquire_fiber(StackSize size) {
  Fiber* fiber = nullptr;
  for (int s = static_cast<int>(size); s < kStackSizeCount; ++s) {
    if (free_fibers_[s]->try_pop(fiber)) return fiber;  // small jobs may borrow large stacks
  }
  return nullptr;
}

void SchedulerCore::requeue(const QueuedJob& job) {
  while (!queues_[static_cast<int>(job.priority)]->try_push(job)) std::this_thread::yield();
  wake(1);
}

void SchedulerCore::handle_landing(const SwitchMessage& message) {
  switch (message.action) {
    case AfterSwitch::Nothing:
      break;
    case AfterSwitch::ReleaseFiber: {
      auto* fiber = static_cast<Fiber*>(message.arg);
      free_fibers_[static_cast<int>(fiber->stack_class)]->try_push(fiber);
      break;
    }
    case AfterSwitch::UnlockCounter:
      static_cast<Counter*>(message.arg)->lock_.unlock();
      break;
    case AfterSwitch::ReadyFiber:
      own_worker()->job_budget = kQueueFullJobBudget;
      make_ready(static_cast<Fiber*>(message.arg));
      break;
  }
}

void SchedulerCore::resume(Worker& worker, Fiber* fiber) {
  worker.current = fiber;
  const SwitchMessage back =
      switch_context(worker.ctx, fiber->ctx, SwitchMessage{nullptr, fiber, AfterSwitch::Nothing, nullptr});
  worker.current = nullptr;
  handle_landing(back);
}

void SchedulerCore::fiber_loop(Fiber* self) {
  for (;;) {
    execute(self->job);
    // Keep going on this fiber while nothing waits to resume: no switch per job.
    Worker* worker = this_worker();
    QueuedJob next;
    if (!worker->exit_requested.load(std::memory_order_relaxed) && !worker->has_held &&
        (worker->job_budget > 0 || !ready_->maybe_nonempty()) && pop_job(next)) {
      if (worker->job_budget > 0) --worker->job_budget;
      if (next.stack <= self->stack_class) {
        self->job = next;
        continue;
      }
      worker->held = next;  // needs a larger stack: the worker finds it one
      worker->has_held = true;
    }
    leave_fiber(*worker, self, AfterSwitch::ReleaseFiber, self);
  }
}

void SchedulerCore::leave_fiber(Worker& worker, Fiber* self, AfterSwitch action, void* arg) {
  // Go straight to the next fiber when there is one: half the switches of a round trip
  // through worker_loop. The worker context still handles exit, held jobs and budgets.
  Fiber* next = nullptr;
  if (!worker.exit_requested.load(std::memory_order_relaxed) && !worker.has_held && worker.job_budget == 0) {
    if (!ready_->try_pop(next)) {
      QueuedJob job;
      if (pop_job(job)) {
        next = acquire_fiber(job.stack);
        if (next) {
          next->job = job;
        } else {
          worker.held = job;
          worker.has_held = true;
        }
      }
    }
  }
  worker.current = next;  // null: back to worker_loop, which tracks current itself
  Context& to = next ? next->ctx : worker.ctx;
  handle_landing(switch_context(self->ctx, to, SwitchMessage{nullptr, next, action, arg}));
}

void SchedulerCore::worker_loop(Worker& worker) {
  set_this_worker(&worker);
  init_thread_context(worker.ctx);
  Fiber* fiber = nullptr;
  while (!worker.exit_requested.load(std::memory_order_acquire)) {
    const bool jobs_first = worker.job_budget > 0;
    if (!jobs_first && ready_->try_pop(fiber)) {
      resume(worker, fiber);
      continue;
    }
    if (!worker.has_held) worker.has_held = pop_job(worker.held);
    if (worker.has_held) {
      if (Fiber* fresh = acquire_fiber(worker.held.stack)) {
        fresh->job = worker.held;
        worker.has_held = false;
        resume(worker, fresh);
        continue;
      }
      if (!warned_pool_exhausted_.exchange(true, std::memory_order_relaxed)) {
        std::fprintf(stderr,
                     "halogen::jobs: fiber pool exhausted (every fiber is parked in a wait or "
                     "yielded on a full job queue); if this persists it is a resource deadlock: "
                     "raise SchedulerConfig::small_fibers/large_fibers or queue_capacity\n");
      }
    }
    worker.job_budget = 0;
    if (ready_->try_pop(fiber)) {
      resume(worker, fiber);
      continue;
    }
    idle(worker);
  }
  if (worker.has_held) {
    requeue(worker.held);
    worker.has_held = false;
  }
  worker.job_budget = 0;
  set_this_worker(nullptr);
}

bool SchedulerCore::has_work(const Worker& worker) const {
  if (worker.exit_requested.load(std::memory_order_relaxed) || ready_->maybe_nonempty()) return true;
  if (worker.has_held) return false;  // only a fiber coming back (ready or freed) helps
  for (const auto& queue : queues_) {
    if (queue->maybe_nonempty()) return true;
  }
  return false;
}

void SchedulerCore::idle(Worker& worker) {
  for (int i = 0; i < kIdleSpins; ++i) {
    if (has_work(worker)) return;
    cpu_relax();
  }
  if (worker.has_held) {
    // Waiting for a fiber to be released, which signals nobody: poll politely.
    std::this_thread::yield();
    return;
  }
  std::uint64_t epoch;
  {
    std::lock_guard<std::mutex> lock(sleep_mutex_);
    epoch = wake_epoch_;
  }
  // Handshake with wake(): we publish "sleeping" then look for work; a submitter publishes
  // work then reads sleepers_ with an RMW. The two RMWs on sleepers_ are ordered: if ours is
  // first the submitter sees a sleeper, if theirs is first we acquire their queued work.
  sleepers_.fetch_add(1, std::memory_order_acq_rel);
  if (!has_work(worker)) {
    std::unique_lock<std::mutex> lock(sleep_mutex_);
    sleep_cv_.wait(lock, [&] {
      return wake_epoch_ != epoch || worker.exit_requested.load(std::memory_order_relaxed);
    });
  }
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
}

void SchedulerCore::wake(std::size_t count) {
  // An RMW rather than a load + fence (TSan does not model fences); see idle().
  if (sleepers_.fetch_add(0, std::memory_order_acq_rel) == 0) return;
  {
    std::lock_guard<std::mutex> lock(sleep_mutex_);
    ++wake_epoch_;
  }
  if (count == 1) {
    sleep_cv_.notify_one();
  } else {
    sleep_cv_.notify_all();
  }
}

void SchedulerCore::leave_main() {
  workers_[0].exit_requested.store(true, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(sleep_mutex_);
    ++wake_epoch_;
  }
  sleep_cv_.notify_all();
}

JobStatus SchedulerCore::run_main(const JobDecl& root) {
  if (own_worker()) {
    return misuse(JobError::InJob, "run_main() from inside a job would block a worker thread");
  }
  if (main_busy_.exchange(true, std::memory_order_acquire)) {
    return misuse(JobError::MainBusy, "run_main() is already running on another thread");
  }
  Worker& main_worker = workers_[0];
  main_worker.exit_requested.store(false, std::memory_order_relaxed);
  RootJob root_job{root, this};
  const JobDecl wrapper{&run_root_job, &root_job, root.priority, root.stack};
  JobStatus status;
  {
    Counter done;
    run(std::span<const JobDecl>(&wrapper, 1), done);
    cpu_set_t previous;
    const bool pinned = pin_threads_ && pthread_getaffinity_np(pthread_self(), sizeof(previous), &previous) == 0;
    if (pinned) pin_this_thread(0);
    worker_loop(main_worker);
    if (pinned) pthread_setaffinity_np(pthread_self(), sizeof(previous), &previous);
    // leave_main() fires inside the root job, just before its finish(): let that land.
    while (done.value() != 0) std::this_thread::yield();
    if (done.failed()) {
      std::snprintf(main_message_, sizeof(main_message_), "%s", done.error_message());
      status = JobStatus{JobError::JobThrew, main_message_};
    }
  }
  main_busy_.store(false, std::memory_order_release);
  return status;
}

}  // namespace detail

JobScheduler::JobScheduler(const SchedulerConfig& config)
    : core_(std::make_unique<detail::SchedulerCore>(config)) {}
JobScheduler::~JobScheduler() = default;

void JobScheduler::run(std::span<const JobDecl> jobs, Counter& counter) { core_->run(jobs, counter); }
JobStatus JobScheduler::wait(Counter& counter, std::uint64_t target) { return core_->wait(counter, target); }
JobStatus JobScheduler::run_main(const JobDecl& root) { return core_->run_main(root); }
std::uint32_t JobScheduler::worker_count() const { return core_->worker_count(); }
std::uint32_t JobScheduler::worker_index() const { return core_->worker_index(); }
bool JobScheduler::in_job() const { return core_->in_job(); }

}  // namespace halogen::jobs
