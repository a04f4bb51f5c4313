// Single-threaded executor; see serial_executor.h.
#include "halogen/ecs/serial_executor.h"

#include "halogen/ecs/check.h"

namespace halogen::ecs {

void SerialExecutor::submit(std::span<const Task> ready) {
  queue_.insert(queue_.end(), ready.begin(), ready.end());
}

void SerialExecutor::wait(const std::atomic<std::uint32_t>& remaining) {
  while (remaining.load(std::memory_order_acquire) != 0) {
    HALOGEN_ECS_CHECK(!queue_.empty(), "SerialExecutor: waiting with nothing left to run (cycle?)");
    const Task t = queue_.front();
    queue_.pop_front();
    t();
  }
}

}  // namespace halogen::ecs
