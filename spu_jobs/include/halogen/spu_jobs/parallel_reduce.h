// parallel_reduce: a deterministic reduction. Chunk boundaries depend only on (begin, end,
// grain) and partials are combined left to right in chunk order on the calling job, so the
// result is bit-identical for any worker count (floating point included). Callers provide
// the partials storage (chunk_count(begin, end, grain) slots): nothing is allocated.
#pragma once

#include <cstddef>
#include <span>

#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::jobs {

// map(first, last) -> T reduces one chunk; combine(T acc, T chunk) -> T folds chunks.
template <class T, class Map, class Combine>
JobStatus parallel_reduce(JobScheduler& scheduler, std::size_t begin, std::size_t end,
                          std::size_t grain, std::span<T> partials, T identity, Map&& map,
                          Combine&& combine, T& result) {
  grain = grain == 0 ? 1 : grain;
  const std::size_t chunks = chunk_count(begin, end, grain);
  if (partials.size() < chunks) {
    return {JobError::BadArgument, "parallel_reduce: partials has fewer slots than chunks"};
  }
  JobStatus status = parallel_for(scheduler, begin, end, grain,
                                  [&](std::size_t first, std::size_t last) {
                                    partials[(first - begin) / grain] = map(first, last);
                                  });
  if (!status.ok()) return status;
  T acc = identity;
  for (std::size_t i = 0; i < chunks; ++i) acc = combine(acc, partials[i]);
  result = acc;
  return status;
}

}  // namespace halogen::jobs
