// SerialExecutor: runs every task on the calling thread, in submission order (FIFO). The
// reference executor: tests, replay verification and tools that want one thread.
#pragma once

#include <deque>

#include "halogen/ecs/executor.h"

namespace halogen::ecs {

class SerialExecutor final : public SystemExecutor {
 public:
  void submit(std::span<const Task> ready) override;
  void wait(const std::atomic<std::uint32_t>& remaining) override;

 private:
  std::deque<Task> queue_;
};

}  // namespace halogen::ecs
