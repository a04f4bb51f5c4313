// Scheduler: runs a frame's systems as a job graph. Systems are registered once with their
// Access; the graph (frame_graph.h) orders conflicting systems by registration order and
// lets the rest run in parallel on the caller's SystemExecutor. Each system records structural
// changes into its own CommandBuffer; at every sync point (add_sync_point, and the end of the
// frame) the buffers of the finished stage are applied in registration order.
// Called by the game loop (gameplay/) once per frame; owns no threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "halogen/ecs/access.h"
#include "halogen/ecs/command_buffer.h"
#include "halogen/ecs/executor.h"
#include "halogen/ecs/frame_graph.h"
#include "halogen/ecs/registry.h"
#include "halogen/ecs/system_context.h"

namespace halogen::ecs {

using SystemFn = std::function<void(SystemContext&)>;

struct FrameResult {
  std::size_t commands_applied = 0;
  std::size_t commands_skipped = 0;  // targeted entities already dead, see CommandBuffer
};

class Scheduler {
 public:
  Scheduler();
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Returns the system's index (its registration position).
  std::uint32_t add_system(std::string name, Access access, SystemFn fn);
  // Systems added after this start only once every earlier system finished and its commands
  // were applied.
  void add_sync_point();

  // The graph of the current registration; rebuilt only when systems are added.
  const FrameGraph& graph();

  // Runs every system once. Structural changes made by the systems are applied before it
  // returns. If systems throw, the stage's commands are discarded and the exception of the
  // lowest-index failing system is rethrown after the stage has drained. Does not advance the
  // registry's frame tick (the caller does, after extraction).
  FrameResult run_frame(Registry& registry, SystemExecutor& executor);

 private:
  struct System;
  static void run_task(void* context, std::uint32_t index) noexcept;
  void run_stage(std::uint32_t stage, SystemExecutor& executor);

  std::vector<SystemDecl> decls_;
  std::vector<std::unique_ptr<System>> systems_;
  std::uint32_t stage_ = 0;
  FrameGraph graph_;
  bool graph_dirty_ = true;

  // Frame state, touched by tasks.
  Registry* registry_ = nullptr;
  SystemExecutor* executor_ = nullptr;
  std::atomic<std::uint32_t> remaining_{0};   // tasks of the stage not finished
  std::atomic<std::uint32_t> in_flight_{0};   // tasks still touching the scheduler
};

}  // namespace halogen::ecs
