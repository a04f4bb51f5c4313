// Skinning cost (issue 6's figure): the Fox (1728 vertices, 24 joints) instanced 64 times
// (110 592 vertices), each instance walking at its own phase.
//   BM_SkinKernel_PlainLoop           skin_vertices() over every instance, one call each, on
//                                     this thread (palettes prepared once): the bare kernel
//   BM_AnimationSystem/threads:T      AnimationSystem::update (clip sampling, palettes, skinning
//                                     jobs of 2048 vertices, bounds) on a T-worker scheduler;
//                                     T = 1 and T = every hardware thread in the same run
//   BM_AnimationSystem_SideBySide/threads:T  each iteration: the plain kernel loop, then the
//                                     system on T workers, back to back (a load change on the
//                                     shared machine hits both)
// Counters: us_per_10k_vertices (real time), vertices; side by side also plain_us, system_us,
// speedup. Timed with steady_clock inside the loop: fibers make Google Benchmark's CPU time
// meaningless.
// --pin sets SchedulerConfig::pin_threads (worker i on CPU i), as spu_jobs_bench does.
// Run: build/bench/gameplay/skinning_bench [--pin] --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/gameplay/results/skinning_bench.json --benchmark_out_format=json
#include <chrono>
#include <string_view>
#include <thread>

#include <benchmark/benchmark.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/animation.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint32_t kFoxes = 64;
constexpr uint32_t kWalk = 1;
bool g_pin = false;

struct Herd {
  render::SceneAsset asset = render::load_gltf(render::asset_path("gltf/Fox/Fox.glb"));
  std::vector<SkinnedModel> models{make_skinned_model(asset, 0)};
  ecs::Registry registry;
  std::vector<std::vector<glm::mat4>> palettes;  // per fox, for the plain loop
  std::vector<std::vector<render::Vertex>> out;
  uint64_t vertices = 0;

  Herd() {
    const float duration = asset.animations[kWalk].duration;
    for (uint32_t i = 0; i < kFoxes; ++i) {
      const ecs::Entity e = registry.create();
      registry.emplace<SkinnedMesh>(e, SkinnedMesh{0});
      Animator a;
      a.clip = kWalk;
      a.time = duration * float(i) / float(kFoxes);
      registry.emplace<Animator>(e, a);
      std::vector<JointPose> pose(asset.nodes.size());
      std::vector<glm::mat4> world(asset.nodes.size());
      palettes.emplace_back(asset.skins[0].joints.size());
      rest_pose(asset.nodes, pose);
      sample_clip(asset.animations[kWalk], a.time, pose);
      world_matrices(asset.nodes, pose, world);
      skinning_matrices(asset.skins[0], world, palettes.back());
      out.emplace_back(models[0].rest.size());
      vertices += models[0].rest.size();
    }
  }
  void plain_loop() {
    for (uint32_t i = 0; i < kFoxes; ++i)
      benchmark::DoNotOptimize(skin_vertices(models[0].rest, models[0].influences, palettes[i], out[i]));
  }
};

Herd& herd() {
  static Herd h;
  return h;
}

jobs::SchedulerConfig workers(int64_t arg) {
  jobs::SchedulerConfig config;
  config.threads = arg > 0 ? uint32_t(arg) : std::max(1u, std::thread::hardware_concurrency());
  config.pin_threads = g_pin;
  return config;
}

void report(benchmark::State& state, double ns, uint64_t vertices) {
  const double per_iteration = ns / double(state.iterations());
  state.counters["us_per_10k_vertices"] = per_iteration / 1e3 / (double(vertices) / 1e4);
  state.counters["vertices"] = double(vertices);
}

void BM_SkinKernel_PlainLoop(benchmark::State& state) {
  Herd& h = herd();
  double ns = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    h.plain_loop();
    benchmark::ClobberMemory();
    ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  }
  report(state, ns, h.vertices);
}
BENCHMARK(BM_SkinKernel_PlainLoop)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_AnimationSystem(benchmark::State& state) {
  Herd& h = herd();
  jobs::JobScheduler scheduler(workers(state.range(0)));
  AnimationSystem system(h.models);
  double ns = 0;
  (void)scheduler.run_main([&] {
    system.update(scheduler, h.registry, 0.0f);  // outputs sized before timing
    for (auto _ : state) {
      const auto t0 = Clock::now();
      system.update(scheduler, h.registry, 1.0f / 60.0f);
      benchmark::ClobberMemory();
      ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    }
  });
  report(state, ns, h.vertices);
  state.counters["workers"] = double(scheduler.worker_count());
}
// threads:0 = every hardware thread.
BENCHMARK(BM_AnimationSystem)->Arg(1)->Arg(0)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_AnimationSystem_SideBySide(benchmark::State& state) {
  Herd& h = herd();
  jobs::JobScheduler scheduler(workers(state.range(0)));
  AnimationSystem system(h.models);
  double plain_ns = 0, system_ns = 0;
  (void)scheduler.run_main([&] {
    system.update(scheduler, h.registry, 0.0f);
    for (auto _ : state) {
      const auto t0 = Clock::now();
      h.plain_loop();
      benchmark::ClobberMemory();
      const auto t1 = Clock::now();
      system.update(scheduler, h.registry, 1.0f / 60.0f);
      benchmark::ClobberMemory();
      const auto t2 = Clock::now();
      plain_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
      system_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
    }
  });
  const double n = double(state.iterations());
  state.counters["plain_us"] = plain_ns / n / 1e3;
  state.counters["system_us"] = system_ns / n / 1e3;
  state.counters["speedup"] = plain_ns / system_ns;
  state.counters["system_us_per_10k_vertices"] = system_ns / n / 1e3 / (double(h.vertices) / 1e4);
  state.counters["workers"] = double(scheduler.worker_count());
}
BENCHMARK(BM_AnimationSystem_SideBySide)->Arg(1)->Arg(0)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace halogen::gameplay

int main(int argc, char** argv) {
  // --pin is ours; strip it before Google Benchmark parses the rest.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--pin") {
      halogen::gameplay::g_pin = true;
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("pinned", halogen::gameplay::g_pin ? "yes" : "no");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
