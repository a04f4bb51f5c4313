// JobScheduler: worker threads, a preallocated fiber pool with two stack sizes, and one
// queue per priority. The engine creates one per process (it is an object, not a singleton)
// and the main thread enters it with run_main(); everything else happens inside jobs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

#include "halogen/spu_jobs/counter.h"
#include "halogen/spu_jobs/job_decl.h"
#include "halogen/spu_jobs/status.h"

namespace halogen::jobs {

namespace detail {
class SchedulerCore;
}

struct SchedulerConfig {
  // Threads that run jobs, counting the one inside run_main() (worker index 0); the scheduler
  // starts threads - 1 background workers. 0 means one per hardware thread.
  std::uint32_t threads = 0;
  std::uint32_t small_fibers = 128;
  std::uint32_t large_fibers = 16;
  std::size_t small_stack_bytes = 64 * 1024;   // x4 under ASan, x2 under TSan/UBSan
  std::size_t large_stack_bytes = 512 * 1024;  // scaled like small_stack_bytes
  // Slots per priority queue (rounded up to a power of two). A full queue makes the
  // submitting fiber yield to let workers drain it; it never allocates.
  std::uint32_t queue_capacity = 16 * 1024;
  // Pin worker i to CPU i (the thread inside run_main() to CPU 0, restored on return). Right
  // for a machine the game owns; on a shared desktop it can pin a worker to a busy core.
  bool pin_threads = false;
};

inline constexpr std::uint32_t kNotAWorker = ~std::uint32_t{0};

class JobScheduler {
 public:
  explicit JobScheduler(const SchedulerConfig& config = {});
  ~JobScheduler();
  JobScheduler(const JobScheduler&) = delete;
  JobScheduler& operator=(const JobScheduler&) = delete;

  // Adds jobs.size() to the counter, then queues the jobs. Callable from jobs and from any
  // thread. The JobDecls are copied; what their data points to must outlive the counter.
  void run(std::span<const JobDecl> jobs, Counter& counter);
  void run(const JobDecl& job, Counter& counter) { run(std::span<const JobDecl>(&job, 1), counter); }

  // Parks the calling fiber (never the thread) until counter.value() <= target. Only valid
  // inside a job of this scheduler: elsewhere asserts in debug, returns NotInJob in release.
  // Reports JobThrew if any job under the counter threw.
  JobStatus wait(Counter& counter, std::uint64_t target = 0);

  // Runs root as a job and lends the calling thread to the scheduler (as worker 0) until the
  // root job returns. This is how the main thread gets into fiber land. The message of a
  // failed status stays valid until the next run_main().
  JobStatus run_main(const JobDecl& root);
  template <class F>
    requires(!std::is_same_v<std::remove_cvref_t<F>, JobDecl>)
  JobStatus run_main(F&& root) {
    JobDecl decl = job_from(root, Priority::High, StackSize::Large);
    return run_main(decl);
  }

  // Threads that can run jobs at once (config.threads); size per-worker scratch with it.
  std::uint32_t worker_count() const;
  // 0..worker_count()-1 on a thread running jobs of this scheduler, kNotAWorker elsewhere.
  // Re-read it after any wait(): a parked fiber may resume on another worker.
  std::uint32_t worker_index() const;
  // True inside a job of this scheduler (where wait() is allowed).
  bool in_job() const;

 private:
  std::unique_ptr<detail::SchedulerCore> core_;
};

}  // namespace halogen::jobs
