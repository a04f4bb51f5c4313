// Particle costs (issue 22's figures): 100 emitters holding 10k or 100k live particles in all
// (each at its cap, rate balancing lifetime, so the count stays put), in front of a camera with
// eight point lights among them.
//   BM_ParticleSystem/particles:P/threads:T    one tick of ParticleSystem::update
//   BM_ParticleVertices/particles:P/threads:T  one FrameExtractor::extract of them (the
//                                              particles' jobs: display positions, light picks,
//                                              back-to-front sorts, four lit corners each)
//   BM_TwoCoreCeiling/threads:T                 the machine's own ceiling, in the same run: pure
//                                              arithmetic (no memory traffic) of about the 10k
//                                              simulation's length, split the same way; where
//                                              its 2-against-1 ratio falls well below 2, the
//                                              second core was not free while the run was made
// P = 10000 and 100000; T = 1 and T = 2 in one run (best with --benchmark_enable_random_interleaving).
// Counters: ns_per_particle (real time per iteration / live particles), live; the ceiling's
// ns_per_run (real time per iteration). Timed with
// steady_clock inside the loop (fibers make Google Benchmark's CPU time meaningless).
// Run: build/bench/gameplay/particle_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/gameplay/results/particle_bench.json --benchmark_out_format=json
#include <vector>
#include <chrono>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/particles.h"
#include "halogen/spu_jobs/parallel_for.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint32_t kEmitters = 100;
constexpr float kTick = 1.0f / 60.0f;

// 100 alpha-blended, lit emitters on a 10 x 10 grid 1 m apart, and eight point lights over them.
void make_field(ecs::Registry& registry, uint32_t total) {
  const uint32_t per_emitter = total / kEmitters;
  for (uint32_t i = 0; i < kEmitters; ++i) {
    const ecs::Entity e = registry.create();
    WorldTransform w;
    w.world = glm::translate(glm::dmat4(1.0), glm::dvec3(double(i % 10), 0.0, double(i / 10)));
    registry.emplace<WorldTransform>(e, w);
    ParticleEmitterComponent c;
    c.settings.seed = i + 1;
    c.settings.lifetime = 2.0f;
    c.settings.max_particles = per_emitter;
    c.settings.burst = per_emitter;  // full from the first tick
    c.settings.rate = float(per_emitter) / c.settings.lifetime;
    c.settings.spread = 0.6f;
    c.settings.drag = 0.3f;
    registry.emplace<ParticleEmitterComponent>(e, c);
  }
  for (uint32_t i = 0; i < 8; ++i) {
    const ecs::Entity e = registry.create();
    WorldTransform w;
    w.world = glm::translate(glm::dmat4(1.0), glm::dvec3(double(i % 4) * 3.0, 1.5, double(i / 4) * 6.0));
    registry.emplace<WorldTransform>(e, w);
    LightComponent l;
    l.light.position = glm::vec3(w.world[3]);
    l.light.radius = 4.0f;
    registry.emplace<LightComponent>(e, l);
  }
}

void BM_ParticleSystem(benchmark::State& state) {
  const auto total = static_cast<uint32_t>(state.range(0));
  ecs::Registry registry;
  make_field(registry, total);
  jobs::SchedulerConfig config;
  config.threads = static_cast<uint32_t>(state.range(1));
  jobs::JobScheduler scheduler(config);
  ParticleSettings settings;
  settings.max_total = total;
  ParticleSystem system(settings);
  double ns = 0;
  uint64_t live = 0;
  (void)scheduler.run_main([&] {
    for (int t = 0; t < 10; ++t) system.update(scheduler, registry, kTick);  // warm: storage grown
    for (auto _ : state) {
      const auto t0 = Clock::now();
      system.update(scheduler, registry, kTick);
      benchmark::ClobberMemory();
      ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
      live += system.stats().live;
    }
  });
  state.counters["ns_per_particle"] = ns / double(live);
  state.counters["live"] = double(live) / double(state.iterations());
}
BENCHMARK(BM_ParticleSystem)
    ->ArgsProduct({{10000, 100000}, {1, 2}})
    ->ArgNames({"particles", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

void BM_ParticleVertices(benchmark::State& state) {
  const auto total = static_cast<uint32_t>(state.range(0));
  ecs::Registry registry;
  make_field(registry, total);
  jobs::SchedulerConfig config;
  config.threads = static_cast<uint32_t>(state.range(1));
  jobs::JobScheduler scheduler(config);
  ParticleSettings settings;
  settings.max_total = total;
  ParticleSystem system(settings);
  FrameExtractor extractor;
  CameraView camera;  // above and behind the field, looking over all of it
  camera.world = glm::inverse(glm::lookAt(glm::dvec3(4.5, 6.0, 18.0), glm::dvec3(4.5, 0.0, 4.5), glm::dvec3(0, 1, 0)));
  camera.zfar = 100.0f;
  render::FrameDescription frame;
  ExtractionStats stats;
  double ns = 0;
  uint64_t quads = 0;
  (void)scheduler.run_main([&] {
    for (int t = 0; t < 10; ++t) system.update(scheduler, registry, kTick);
    extractor.extract(scheduler, registry, {}, camera, frame, stats);  // warm: storage grown
    for (auto _ : state) {
      stats = ExtractionStats{};
      const auto t0 = Clock::now();
      extractor.extract(scheduler, registry, {}, camera, frame, stats);
      benchmark::ClobberMemory();
      ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
      quads += stats.particles;
    }
  });
  state.counters["ns_per_particle"] = ns / double(quads);
  state.counters["live"] = double(quads) / double(state.iterations());
}
BENCHMARK(BM_ParticleVertices)
    ->ArgsProduct({{10000, 100000}, {1, 2}})
    ->ArgNames({"particles", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

void BM_TwoCoreCeiling(benchmark::State& state) {
  jobs::SchedulerConfig config;
  config.threads = static_cast<uint32_t>(state.range(0));
  jobs::JobScheduler scheduler(config);
  // Split as the 10k simulation is: ParticleSettings::jobs_per_worker even jobs per worker,
  // about 100 us of dependent multiply-adds in all.
  const std::size_t chunks = ParticleSettings{}.jobs_per_worker * config.threads;
  const int steps_per_chunk = int(50000 / chunks);
  std::vector<double> sums(chunks);
  double ns = 0;
  (void)scheduler.run_main([&] {
    for (auto _ : state) {
      const auto t0 = Clock::now();
      (void)jobs::parallel_for(scheduler, 0, chunks, 1, [&](std::size_t a, std::size_t b) {
        for (std::size_t c = a; c < b; ++c) {
          double x = double(c) + 1.0;
          for (int k = 0; k < steps_per_chunk; ++k) x = x * 1.0000001 + 1e-7;
          sums[c] = x;
        }
      });
      benchmark::DoNotOptimize(sums);
      ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    }
  });
  state.counters["ns_per_run"] = ns / double(state.iterations());
}
BENCHMARK(BM_TwoCoreCeiling)->ArgsProduct({{1, 2}})->ArgNames({"threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace halogen::gameplay

BENCHMARK_MAIN();
