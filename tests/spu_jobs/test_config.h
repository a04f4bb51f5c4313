// Shared knobs of the spu_jobs tests: worker counts to sweep and sizes that shrink under
// sanitizers (which run 5-20x slower) so the suite stays within seconds.
#pragma once

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "halogen/spu_jobs/scheduler.h"

namespace halogen::jobs::test {

#if defined(HALOGEN_SANITIZE_THREAD) || defined(HALOGEN_SANITIZE_ADDRESS)
inline constexpr std::uint32_t kSanitizerSlowdown = 4;
#else
inline constexpr std::uint32_t kSanitizerSlowdown = 1;
#endif

// 1 (main thread alone), 2 (one per core here), 4 (oversubscribed: shakes out races).
inline constexpr std::uint32_t kWorkerCounts[] = {1, 2, 4};

// Names parameterised tests "…/2_workers" instead of "…/1".
inline std::string worker_count_name(const ::testing::TestParamInfo<std::uint32_t>& info) {
  return std::to_string(info.param) + "_workers";
}

inline SchedulerConfig config_with(std::uint32_t threads) {
  SchedulerConfig config;
  config.threads = threads;
  return config;
}

}  // namespace halogen::jobs::test
