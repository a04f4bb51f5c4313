// Fiber contexts and the one function that switches between them. Used only by
// SchedulerCore. Every switch goes through switch_context() so that the TSan and ASan
// fiber annotations can never be forgotten on one path.
#pragma once

#include <cstddef>
#include <cstdint>

#include <boost/context/detail/fcontext.hpp>

#include "halogen/spu_jobs/job_decl.h"

namespace halogen::jobs {
class Counter;
}

namespace halogen::jobs::detail {

class SchedulerCore;
struct Fiber;

// A place execution can be parked: a fiber, or a worker thread's own stack.
struct Context {
  boost::context::detail::fcontext_t fctx = nullptr;
  const void* stack_bottom = nullptr;  // lowest usable address, for ASan
  std::size_t stack_size = 0;
  void* tsan_fiber = nullptr;
};

// Work to do on the destination side once the source's registers are saved: only then may
// another thread pick the source fiber up.
enum class AfterSwitch : std::uint8_t { Nothing, ReleaseFiber, UnlockCounter, ReadyFiber };

struct SwitchMessage {
  Context* from;
  Fiber* to_fiber;  // set when switching into a fiber (its entry function needs it)
  AfterSwitch action;
  void* arg;
};

struct QueuedJob {
  void (*fn)(void*) = nullptr;
  void* data = nullptr;
  Counter* counter = nullptr;
  Priority priority = Priority::Normal;
  StackSize stack = StackSize::Small;
};

struct Fiber {
  Context ctx;
  QueuedJob job;
  StackSize stack_class = StackSize::Small;
  SchedulerCore* core = nullptr;
  void* mapping = nullptr;  // guard page + stack
  std::size_t mapping_bytes = 0;
};


// Maps a stack with a guard page below it and prepares the fiber to start in entry.
bool create_fiber(Fiber& fiber, std::size_t stack_bytes,
                  void (*entry)(boost::context::detail::transfer_t));
void destroy_fiber(Fiber& fiber);

// The worker thread's own context; call once on the thread before its first switch.
void init_thread_context(Context& ctx);

// Saves the current registers into *message.from (on the far side) and jumps to `to`.
// Returns, on the caller's stack, the message of whoever switched back to it.
SwitchMessage switch_context(Context& from, Context& to, const SwitchMessage& message);

// First thing a fiber entry does: completes the sanitizer switch and records the source.
const SwitchMessage& land_in_new_fiber(boost::context::detail::transfer_t transfer);

}  // namespace halogen::jobs::detail
