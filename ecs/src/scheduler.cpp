// Job-graph execution of systems; see scheduler.h.
#include "halogen/ecs/scheduler.h"

#include <thread>

#include "halogen/ecs/check.h"

namespace halogen::ecs {

struct Scheduler::System {
  SystemFn fn;
  CommandBuffer commands;
  std::atomic<std::uint32_t> pending{0};  // unfinished predecessors this frame
  std::exception_ptr error;
};

Scheduler::Scheduler() = default;
Scheduler::~Scheduler() = default;

std::uint32_t Scheduler::add_system(std::string name, Access access, SystemFn fn) {
  HALOGEN_ECS_CHECK(static_cast<bool>(fn), "add_system " + name + ": empty function");
  HALOGEN_ECS_CHECK(registry_ == nullptr, "add_system " + name + " while a frame runs");
  decls_.push_back(SystemDecl{std::move(name), std::move(access), stage_});
  auto system = std::make_unique<System>();
  system->fn = std::move(fn);
  systems_.push_back(std::move(system));
  graph_dirty_ = true;
  return static_cast<std::uint32_t>(decls_.size() - 1);
}

void Scheduler::add_sync_point() {
  // Only a sync point with systems before it starts a new stage; repeated calls are one.
  if (!decls_.empty() && decls_.back().stage == stage_) {
    ++stage_;
    graph_dirty_ = true;
  }
}

const FrameGraph& Scheduler::graph() {
  if (graph_dirty_) {
    const std::uint32_t stages = decls_.empty() ? 0 : decls_.back().stage + 1;
    graph_ = build_frame_graph(decls_, stages);
    graph_dirty_ = false;
  }
  return graph_;
}

void Scheduler::run_task(void* context, std::uint32_t index) noexcept {
  auto& self = *static_cast<Scheduler*>(context);
  System& system = *self.systems_[index];
  const SystemDecl& decl = self.decls_[index];
  try {
    SystemContext ctx(*self.registry_, decl.access, system.commands, decl.name);
    system.fn(ctx);
  } catch (...) {
    system.error = std::current_exception();
  }
  // Successors that this task made ready, submitted as one batch. Systems have few
  // successors; the vector allocates only when one has many.
  std::vector<Task> ready;
  for (std::uint32_t s : self.graph_.nodes[index].successors) {
    if (self.systems_[s]->pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      ready.push_back(Task{&Scheduler::run_task, &self, s});
    }
  }
  if (!ready.empty()) self.executor_->submit(ready);
  if (self.remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) self.remaining_.notify_all();
  // Last touch of the scheduler from this thread: run_stage does not return before every
  // task got here, so the scheduler may be destroyed right after run_frame.
  self.in_flight_.fetch_sub(1, std::memory_order_release);
}

void Scheduler::run_stage(std::uint32_t stage, SystemExecutor& executor) {
  const std::uint32_t begin = graph_.stage_begin[stage];
  const std::uint32_t end = graph_.stage_begin[stage + 1];
  if (begin == end) return;
  std::vector<Task> roots;
  for (std::uint32_t i = begin; i < end; ++i) {
    const auto preds = static_cast<std::uint32_t>(graph_.nodes[i].predecessors.size());
    systems_[i]->pending.store(preds, std::memory_order_relaxed);
    systems_[i]->error = nullptr;
    if (preds == 0) roots.push_back(Task{&Scheduler::run_task, this, i});
  }
  remaining_.store(end - begin, std::memory_order_release);
  in_flight_.store(end - begin, std::memory_order_release);
  executor.submit(roots);
  executor.wait(remaining_);
  // The gap between a task's final decrement of remaining_ and of in_flight_ is a few
  // instructions; spin it out.
  while (in_flight_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
}

FrameResult Scheduler::run_frame(Registry& registry, SystemExecutor& executor) {
  graph();
  for (const SystemDecl& d : decls_) {
    for (const ComponentAccess& a : d.access.read_list()) a.ensure_pool(registry);
    for (const ComponentAccess& a : d.access.write_list()) a.ensure_pool(registry);
  }
  registry_ = &registry;
  executor_ = &executor;
  FrameResult result;
  try {
    for (std::uint32_t stage = 0; stage < graph_.stage_count(); ++stage) {
      run_stage(stage, executor);
      const std::uint32_t begin = graph_.stage_begin[stage];
      const std::uint32_t end = graph_.stage_begin[stage + 1];
      for (std::uint32_t i = begin; i < end; ++i) {
        if (systems_[i]->error) {
          for (std::uint32_t j = begin; j < end; ++j) systems_[j]->commands.clear();
          std::rethrow_exception(systems_[i]->error);
        }
      }
      // The sync point: registration order makes the merged result independent of timing.
      for (std::uint32_t i = begin; i < end; ++i) {
        const ApplyResult applied = systems_[i]->commands.apply(registry);
        result.commands_applied += applied.applied;
        result.commands_skipped += applied.skipped;
      }
    }
  } catch (...) {
    registry_ = nullptr;
    executor_ = nullptr;
    throw;
  }
  registry_ = nullptr;
  executor_ = nullptr;
  return result;
}

}  // namespace halogen::ecs
