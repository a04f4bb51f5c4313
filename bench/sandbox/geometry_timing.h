// What the sandbox's device benches share (prebaked_bench, draw_order_bench): one frame rendered
// once to make its pipelines, then once per benchmark iteration with the geometry pass's GPU time
// (timestamp queries) as the iteration's manual time.
#pragma once

#include <benchmark/benchmark.h>

#include "halogen/render/deferred_renderer.h"

namespace halogen::sandbox {

// Returns the frames' mean wall time (submit to fence), for the `frame_ms` counter.
inline double time_geometry_pass(benchmark::State& state, render::DeferredRenderer& renderer,
                                 const render::FrameDescription& frame, const render::GpuScene& scene) {
  double frame_ms = 0.0;
  renderer.render(frame, scene);  // warm: pipelines made
  for (auto _ : state) {
    const render::FrameStats stats = renderer.render(frame, scene);
    const render::PassStats* geometry = stats.pass("geometry");
    state.SetIterationTime(geometry && geometry->timed ? geometry->gpu_ms * 1e-3 : 0.0);
    frame_ms += stats.frame_ms;
  }
  return frame_ms / double(state.iterations());
}

}  // namespace halogen::sandbox
