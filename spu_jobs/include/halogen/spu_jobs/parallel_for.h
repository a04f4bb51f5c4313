// parallel_for: splits [begin, end) into grain-sized chunks run by at most worker_count() jobs,
// the calling job among them. Called from inside jobs; fn is fn(std::size_t first, std::size_t
// last) over a half-open sub-range. Allocates nothing.
//
// The calling job takes chunks from the front, the helpers from the back, until they meet: a
// call made every frame over the same data mostly gives each core the same part of it again
// (its cache still holds it), and the load still balances. When its own chunks are done the
// caller spins briefly for the helpers' last chunks before it parks: a park and a resume cost
// a cross-core hand-off each, and the resume may move the caller to the other core.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <type_traits>

#include "halogen/spu_jobs/detail/spin_lock.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::jobs {

namespace detail {

// Spins at the join before parking: about the length of a small chunk (cpu_relax is tens of
// cycles), far below a time slice, so a helper that has not even started costs little.
inline constexpr int kJoinSpins = 256;

template <class F>
struct ForState {
  // A chunk is claimed by counting it in `claimed` (at most chunk_count succeed), then numbered
  // from the front (the caller) or the back (helpers): front + back claims never exceed the
  // count, so the two ends never hand out one chunk twice. Each cursor on its own line.
  alignas(64) std::atomic<std::size_t> claimed{0};
  alignas(64) std::atomic<std::size_t> front{0};
  alignas(64) std::atomic<std::size_t> back{0};
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t grain = 1;
  std::size_t chunk_count = 0;
  F* fn = nullptr;
};

template <class F>
void run_for_chunks(ForState<F>& state, bool from_front) {
  try {
    for (;;) {
      if (state.claimed.fetch_add(1, std::memory_order_relaxed) >= state.chunk_count) return;
      const std::size_t chunk = from_front ? state.front.fetch_add(1, std::memory_order_relaxed)
                                           : state.chunk_count - 1 - state.back.fetch_add(1, std::memory_order_relaxed);
      const std::size_t first = state.begin + chunk * state.grain;
      (*state.fn)(first, std::min(first + state.grain, state.end));
    }
  } catch (...) {
    // Stop handing out chunks: the range is failed anyway, finish fast.
    state.claimed.store(state.chunk_count, std::memory_order_relaxed);
    throw;
  }
}

template <class F>
void for_helper_job(void* data) {
  run_for_chunks(*static_cast<ForState<F>*>(data), false);
}

}  // namespace detail

inline std::size_t chunk_count(std::size_t begin, std::size_t end, std::size_t grain) {
  if (end <= begin) return 0;
  grain = grain == 0 ? 1 : grain;
  return (end - begin + grain - 1) / grain;
}

// Runs under the caller's counter so a failure keeps the first exception's message there
// (counter.error_message()). The counter must have no other jobs in flight.
template <class F>
JobStatus parallel_for(JobScheduler& scheduler, Counter& counter, std::size_t begin,
                       std::size_t end, std::size_t grain, F&& fn,
                       Priority priority = Priority::Normal) {
  using Fn = std::remove_reference_t<F>;
  // Waiting is part of the contract; outside a job wait() itself reports the misuse.
  if (!scheduler.in_job()) return scheduler.wait(counter);

  detail::ForState<Fn> state;
  state.begin = begin;
  state.end = end;
  state.grain = grain == 0 ? 1 : grain;
  state.chunk_count = chunk_count(begin, end, state.grain);
  state.fn = &fn;
  if (state.chunk_count == 0) return {};

  // One helper per other worker at most: they pull chunks, so more jobs would only add
  // queue traffic. Declared in small groups to keep the stack footprint fixed.
  const std::size_t helpers =
      std::min<std::size_t>(state.chunk_count, scheduler.worker_count()) - 1;
  constexpr std::size_t kGroup = 16;
  std::array<JobDecl, kGroup> decls;
  for (std::size_t queued = 0; queued < helpers;) {
    const std::size_t n = std::min(kGroup, helpers - queued);
    for (std::size_t i = 0; i < n; ++i) {
      decls[i] = JobDecl{&detail::for_helper_job<Fn>, &state, priority, StackSize::Small};
    }
    scheduler.run(std::span<const JobDecl>(decls.data(), n), counter);
    queued += n;
  }
  try {
    detail::run_for_chunks(state, true);
  } catch (const std::exception& e) {
    counter.fail(e.what());
  } catch (...) {
    counter.fail("parallel_for body threw a non-std exception");
  }
  for (int spin = 0; spin < detail::kJoinSpins && counter.value() != 0; ++spin) detail::cpu_relax();
  return scheduler.wait(counter);
}

template <class F>
JobStatus parallel_for(JobScheduler& scheduler, std::size_t begin, std::size_t end,
                       std::size_t grain, F&& fn, Priority priority = Priority::Normal) {
  Counter counter;
  JobStatus status = parallel_for(scheduler, counter, begin, end, grain, fn, priority);
  // The counter dies with this frame; hand back a message that outlives it.
  if (status.error == JobError::JobThrew) {
    status.message = "parallel_for: a chunk threw (pass a Counter to keep its message)";
  }
  return status;
}

}  // namespace halogen::jobs
