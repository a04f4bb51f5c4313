// Fiber stacks and context switches over Boost.Context fcontext, with the sanitizer
// annotations TSan and ASan need to follow execution across stacks. Used by SchedulerCore.
#include "fiber.h"

#include <sys/mman.h>
#include <unistd.h>

#if defined(HALOGEN_SANITIZE_THREAD)
#include <sanitizer/tsan_interface.h>
#endif
#if defined(HALOGEN_SANITIZE_ADDRESS)
#include <sanitizer/asan_interface.h>
#include <sanitizer/common_interface_defs.h>
#endif

namespace halogen::jobs::detail {

namespace bc = boost::context::detail;

namespace {

// On landing, the switcher's registers now live in transfer.fctx: store them in its context
// before anything can let another thread resume it.
const SwitchMessage& record_source(bc::transfer_t transfer) {
  const auto* message = static_cast<const SwitchMessage*>(transfer.data);
  message->from->fctx = transfer.fctx;
  return *message;
}

}  // namespace

bool create_fiber(Fiber& fiber, std::size_t stack_bytes, void (*entry)(bc::transfer_t)) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  stack_bytes = (stack_bytes + page - 1) / page * page;
  const std::size_t bytes = stack_bytes + page;
  void* mapping = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (mapping == MAP_FAILED) return false;
  // Overflowing a fixed-size stack must crash at once, not scribble over a neighbour.
  mprotect(mapping, page, PROT_NONE);
  fiber.mapping = mapping;
  fiber.mapping_bytes = bytes;
  char* bottom = static_cast<char*>(mapping) + page;
  fiber.ctx.stack_bottom = bottom;
  fiber.ctx.stack_size = stack_bytes;
  fiber.ctx.fctx = bc::make_fcontext(bottom + stack_bytes, stack_bytes, entry);
  // TSan's fiber context is created on first use (switch_context): each one costs as much as
  // a thread context and most pooled fibers of a short-lived scheduler never run.
  return true;
}

void destroy_fiber(Fiber& fiber) {
  if (!fiber.mapping) return;
#if defined(HALOGEN_SANITIZE_THREAD)
  if (fiber.ctx.tsan_fiber) __tsan_destroy_fiber(fiber.ctx.tsan_fiber);
#endif
#if defined(HALOGEN_SANITIZE_ADDRESS)
  // Frames of a fiber parked forever leave poisoned redzones; clear them before reuse.
  ASAN_UNPOISON_MEMORY_REGION(fiber.mapping, fiber.mapping_bytes);
#endif
  munmap(fiber.mapping, fiber.mapping_bytes);
  fiber.mapping = nullptr;
}

void init_thread_context(Context& ctx) {
  ctx.fctx = nullptr;
#if defined(HALOGEN_SANITIZE_THREAD)
  ctx.tsan_fiber = __tsan_get_current_fiber();
#endif
  // ASan bounds of a thread stack are learned from the first switch into a fiber.
}

SwitchMessage switch_context(Context& from, Context& to, const SwitchMessage& message) {
  SwitchMessage outgoing = message;
  outgoing.from = &from;
#if defined(HALOGEN_SANITIZE_ADDRESS)
  void* fake_stack = nullptr;
  __sanitizer_start_switch_fiber(&fake_stack, to.stack_bottom, to.stack_size);
#endif
#if defined(HALOGEN_SANITIZE_THREAD)
  if (!to.tsan_fiber) to.tsan_fiber = __tsan_create_fiber(0);
  // Sync (flag 0): hand-offs between a worker and its fiber carry the data passed along.
  __tsan_switch_to_fiber(to.tsan_fiber, 0);
#endif
  const bc::transfer_t back = bc::jump_fcontext(to.fctx, &outgoing);
#if defined(HALOGEN_SANITIZE_ADDRESS)
  const void* source_bottom = nullptr;
  std::size_t source_size = 0;
  __sanitizer_finish_switch_fiber(fake_stack, &source_bottom, &source_size);
#endif
  const SwitchMessage& incoming = record_source(back);
#if defined(HALOGEN_SANITIZE_ADDRESS)
  incoming.from->stack_bottom = source_bottom;
  incoming.from->stack_size = source_size;
#endif
  return incoming;
}

const SwitchMessage& land_in_new_fiber(bc::transfer_t transfer) {
#if defined(HALOGEN_SANITIZE_ADDRESS)
  const void* source_bottom = nullptr;
  std::size_t source_size = 0;
  __sanitizer_finish_switch_fiber(nullptr, &source_bottom, &source_size);
#endif
  const SwitchMessage& incoming = record_source(transfer);
#if defined(HALOGEN_SANITIZE_ADDRESS)
  incoming.from->stack_bottom = source_bottom;
  incoming.from->stack_size = source_size;
#endif
  return incoming;
}

}  // namespace halogen::jobs::detail
