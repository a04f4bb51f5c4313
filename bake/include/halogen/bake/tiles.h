// Ray work as jobs. Image space: a w x h grid cut into square tiles, each tile one chunk of
// jobs::parallel_for on the fiber scheduler. A tile writes only its own pixels, and whatever
// is random in it is seeded per pixel (sample_seed), so the image is the same for any worker
// count and any order the workers take the tiles in. Called by ground_truth.cpp.
#pragma once

#include <cstdint>
#include <functional>

#include "halogen/bake/progress.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::bake {

struct Tile {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1)
};

constexpr uint32_t kDefaultTileSize = 16;

// Runs `fn` once per tile, in jobs of `jobs` (entering it through run_main when the caller is
// not already in a job). Progress advances by one per tile. Returns false when the run was
// cancelled before every tile ran. An exception thrown by `fn` is rethrown as bake::Error with
// its message.
bool run_tiles(jobs::JobScheduler& jobs, uint32_t width, uint32_t height, uint32_t tile_size,
               const std::function<void(const Tile&)>& fn, const RunControl& control = {});

// The same for `count` independent work items (probes' sample blocks, texels' rows): `fn(i)`
// once per item, progress by one per item.
bool run_items(jobs::JobScheduler& jobs, uint64_t count, const std::function<void(uint64_t)>& fn, const RunControl& control = {});

// Tiles of a w x h image at `tile_size` (what the progress bar counts).
uint64_t tile_count(uint32_t width, uint32_t height, uint32_t tile_size);

// A well-mixed 32-bit seed for sample `sample` of pixel `pixel` (PCG-style hash): the same on
// every run and worker. `stream` separates independent uses (jitter, light sampling, ...).
uint32_t sample_seed(uint64_t pixel, uint32_t sample, uint32_t stream);
// Uniform [0, 1) from a seed, then the seed advanced.
float next_uniform(uint32_t& state);

}  // namespace halogen::bake
