// JobStatus: what wait(), run_main(), parallel_for() and parallel_reduce() report back.
// Failures are values in release builds; misuse also asserts in debug builds (see docs).
#pragma once

#include <cstdint>

namespace halogen::jobs {

enum class JobError : std::uint8_t {
  None,
  JobThrew,     // a job under the counter threw; message is the first exception's what()
  NotInJob,     // wait() (or a helper that waits) called outside a job of this scheduler
  InJob,        // run_main() called from inside a job: it would block a worker thread
  MainBusy,     // run_main() already running on another thread
  BadArgument,  // e.g. parallel_reduce given too few partial slots
};

struct [[nodiscard]] JobStatus {
  JobError error = JobError::None;
  const char* message = "";  // never null; owned by the counter/scheduler, see docs

  bool ok() const { return error == JobError::None; }
  explicit operator bool() const { return ok(); }
};

}  // namespace halogen::jobs
