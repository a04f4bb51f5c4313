// See tiles.h.
#include "halogen/bake/tiles.h"

#include <string>

#include "halogen/bake/error.h"
#include "halogen/spu_jobs/counter.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::bake {

uint64_t tile_count(uint32_t width, uint32_t height, uint32_t tile_size) {
  tile_size = tile_size == 0 ? kDefaultTileSize : tile_size;
  return uint64_t((width + tile_size - 1) / tile_size) * uint64_t((height + tile_size - 1) / tile_size);
}

bool run_items(jobs::JobScheduler& jobs, uint64_t count, const std::function<void(uint64_t)>& fn, const RunControl& control) {
  std::atomic<bool> skipped{false};
  auto body = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      if (control.cancelled()) {
        skipped.store(true, std::memory_order_relaxed);
        return;
      }
      fn(i);
      if (control.progress) control.progress->advance(1);
    }
  };
  std::string failure;
  auto run = [&] {
    jobs::Counter counter;
    const jobs::JobStatus status = jobs::parallel_for(jobs, counter, 0, count, 1, body);
    if (status.ok()) return;
    failure = counter.error_message();
    if (failure.empty()) failure = status.message;
  };
  if (jobs.in_job()) {
    run();
  } else {
    const jobs::JobStatus status = jobs.run_main(run);
    if (!status.ok() && failure.empty()) failure = status.message;
  }
  if (!failure.empty()) throw Error("ray tracing jobs: " + failure);
  return !skipped.load() && !control.cancelled();
}

bool run_tiles(jobs::JobScheduler& jobs, uint32_t width, uint32_t height, uint32_t tile_size,
               const std::function<void(const Tile&)>& fn, const RunControl& control) {
  tile_size = tile_size == 0 ? kDefaultTileSize : tile_size;
  const uint32_t across = (width + tile_size - 1) / tile_size;
  return run_items(
      jobs, tile_count(width, height, tile_size),
      [&](uint64_t t) {
        Tile tile;
        tile.x0 = uint32_t(t % across) * tile_size;
        tile.y0 = uint32_t(t / across) * tile_size;
        tile.x1 = std::min(tile.x0 + tile_size, width);
        tile.y1 = std::min(tile.y0 + tile_size, height);
        fn(tile);
      },
      control);
}

uint32_t sample_seed(uint64_t pixel, uint32_t sample, uint32_t stream) {
  // Two rounds of the PCG output permutation over a mix of the three inputs.
  auto pcg = [](uint32_t v) {
    const uint32_t state = v * 747796405u + 2891336453u;
    const uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
  };
  uint32_t h = pcg(uint32_t(pixel) ^ pcg(uint32_t(pixel >> 32) + 0x9e3779b9u));
  h = pcg(h ^ (sample * 0x85ebca6bu));
  return pcg(h ^ (stream * 0xc2b2ae35u + 0x27d4eb2fu));
}

float next_uniform(uint32_t& state) {
  state = state * 747796405u + 2891336453u;
  uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  word = (word >> 22u) ^ word;
  return float(word >> 8) * (1.0f / 16777216.0f);
}

}  // namespace halogen::bake
