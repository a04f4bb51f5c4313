// See job_executor.h.
#include "halogen/gameplay/job_executor.h"

#include <stdexcept>
#include <string>

namespace halogen::gameplay {

JobExecutor::JobExecutor(jobs::JobScheduler& scheduler, std::uint32_t max_tasks_per_frame)
    : scheduler_(scheduler), tasks_(max_tasks_per_frame) {}

void JobExecutor::submit(std::span<const ecs::Task> ready) {
  jobs::JobDecl decls[64];
  std::size_t pending = 0;
  auto flush = [&] {
    if (pending) scheduler_.run(std::span<const jobs::JobDecl>(decls, pending), counter_);
    pending = 0;
  };
  for (const ecs::Task& task : ready) {
    const std::uint32_t slot = used_.fetch_add(1, std::memory_order_relaxed);
    if (slot >= tasks_.size())
      throw std::length_error("JobExecutor: more than " + std::to_string(tasks_.size()) +
                              " system tasks in one frame; raise max_tasks_per_frame");
    tasks_[slot] = task;
    decls[pending++] = jobs::JobDecl{[](void* data) { (*static_cast<ecs::Task*>(data))(); }, &tasks_[slot]};
    if (pending == std::size(decls)) flush();
  }
  flush();
}

void JobExecutor::wait(const std::atomic<std::uint32_t>& remaining) {
  // Tasks submit their successors before they finish, so the counter cannot reach zero while
  // the frame still has work; once it does, every task of the stage has run.
  const jobs::JobStatus status = scheduler_.wait(counter_);
  (void)remaining;
  used_.store(0, std::memory_order_relaxed);
  if (!status.ok()) {
    const std::string message = counter_.error_message();
    counter_.reset();
    throw std::runtime_error("a system job failed: " + message);
  }
}

}  // namespace halogen::gameplay
