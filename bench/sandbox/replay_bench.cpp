// Replay speed (issue 8's figures), on the recorded courtyard fight (tests/replays: 960 ticks,
// shooting, decals, impact lights, Foxes, the sun):
//   BM_ReplaySimulation      every tick simulated and state-hashed, nothing rendered (what the
//                            divergence check costs); counter ticks_per_s
//   BM_ReplayStateHash       the state hash alone, on the level after the whole replay
//   BM_ReplayMarkerFrames    the CI check: every tick simulated and hashed, the 4 frame markers
//                            rendered at 320x180 and read back
//   BM_ReplayCaptureAll/N    a capture of every Nth tick at 320x180 (N = 2: a 30 fps video)
// Run: build/bench/sandbox/replay_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=replay_bench.json --benchmark_out_format=json
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::sandbox {
namespace {

constexpr uint32_t kW = 320, kH = 180;
const std::string kReplay = std::string(HALOGEN_TEST_REPLAY_DIR) + "/courtyard_fight.hreplay";

struct Renderer {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, render::PipelineCache::default_folder()};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
};

// Plays the whole replay once; `capture(tick)` says which ticks' frames to draw.
template <class Capture>
void play(benchmark::State& state, Renderer* r, Capture capture) {
  const Replay replay = load_replay(kReplay);
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  uint64_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Level level = load_replay_level(replay, kReplay, float(kW) / float(kH));
    std::unique_ptr<render::GpuScene> scene;
    if (r) {
      scene = r->renderer.upload(level.asset, &level.lightmaps);
      r->renderer.set_decals(level.decals);
    }
    Game game(std::move(level), jobs, replay.tick_seconds);
    render::FrameDescription frame;
    state.ResumeTiming();
    ReplayRun run;
    const jobs::JobStatus status = jobs.run_main([&] {
      run = run_replay(game, replay, [&](uint64_t tick) {
        if (!r || !capture(tick)) return;
        game.extract_tick(float(kW) / float(kH), frame);
        r->renderer.render(frame, *scene);
        benchmark::DoNotOptimize(r->renderer.read_output());
        ++frames;
      });
    });
    if (!status.ok() || run.divergence) state.SkipWithError("the replay failed or diverged");
  }
  state.counters["ticks_per_s"] = benchmark::Counter(double(replay.inputs.size()) * double(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["frames"] = double(frames) / double(state.iterations());
}

void BM_ReplaySimulation(benchmark::State& state) { play(state, nullptr, [](uint64_t) { return false; }); }
BENCHMARK(BM_ReplaySimulation)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_ReplayStateHash(benchmark::State& state) {
  const Replay replay = load_replay(kReplay);
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_replay_level(replay, kReplay, 16.0f / 9.0f), jobs, replay.tick_seconds);
  if (!jobs.run_main([&] { run_replay(game, replay); }).ok()) state.SkipWithError("the replay failed");
  for (auto _ : state) benchmark::DoNotOptimize(game.state_hash());
}
BENCHMARK(BM_ReplayStateHash)->Unit(benchmark::kMicrosecond);

void BM_ReplayMarkerFrames(benchmark::State& state) {
  const Replay replay = load_replay(kReplay);
  Renderer r;
  play(state, &r, [&](uint64_t tick) {
    for (const ReplayMarker& m : replay.markers)
      if (m.tick == tick && (m.checks & kCheckFrame)) return true;
    return false;
  });
}
BENCHMARK(BM_ReplayMarkerFrames)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_ReplayCaptureAll(benchmark::State& state) {
  const auto every = uint64_t(state.range(0));
  Renderer r;
  play(state, &r, [every](uint64_t tick) { return tick % every == 0; });
}
BENCHMARK(BM_ReplayCaptureAll)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace halogen::sandbox

BENCHMARK_MAIN();
