// JobExecutor: runs the ECS Scheduler's systems as jobs on the fiber job system. This is the
// glue that lets ecs/ and spu_jobs/ stay independent of each other. Must be used from inside
// a job (JobScheduler::run_main); waiting parks the fiber, never the thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "halogen/ecs/executor.h"
#include "halogen/spu_jobs/counter.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {

class JobExecutor final : public ecs::SystemExecutor {
 public:
  // `max_tasks_per_frame` bounds the systems of one frame (their copies live in a fixed array,
  // so submitting allocates nothing).
  JobExecutor(jobs::JobScheduler& scheduler, std::uint32_t max_tasks_per_frame = 256);

  void submit(std::span<const ecs::Task> ready) override;
  void wait(const std::atomic<std::uint32_t>& remaining) override;

 private:
  jobs::JobScheduler& scheduler_;
  std::vector<ecs::Task> tasks_;      // copies of submitted tasks, stable until wait() returns
  std::atomic<std::uint32_t> used_{0};
  jobs::Counter counter_;
};

}  // namespace halogen::gameplay
