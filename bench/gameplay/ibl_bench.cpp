// Image-based lighting costs (issue 21's figures): 1000 objects in view over a 20 x 20 grid of
// probes 2 m apart (each probe's coefficients different), the camera turning a little every
// frame so every map is made again.
//   BM_IblJob/objects:1000/threads:T   one FrameExtractor::extract with the IBL job against the
//                                      same extract with it off, side by side in one loop:
//                                      ns_per_object is the difference per object
//   BM_IblReused/objects:1000/threads:T the same with nothing changing (every map kept)
//   BM_IblObject                        one object's map on one thread: the four nearest probes,
//                                       their blend, the rotation and the 8x8 encoding
// T = 1 and 2 in one run. Timed with steady_clock inside the loop (fibers make Google
// Benchmark's CPU time meaningless).
// Run: build/bench/gameplay/ibl_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/gameplay/results/ibl_bench.json --benchmark_out_format=json
#include <chrono>
#include <random>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/ibl.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

using Clock = std::chrono::steady_clock;

render::Sh9 random_sh(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  render::Sh9 sh;
  for (auto& c : sh.c) c = glm::vec3(u(rng), u(rng), u(rng)) * 0.3f;
  return sh;
}

struct Field {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  explicit Field(uint32_t objects) {
    render::MaterialAsset m;
    trees.push_back(render::single_mesh_tree(asset, render::add_box(asset, glm::vec3(0.2f), glm::mat4(1.0f),
                                                                    render::add_material(asset, m))));
    std::mt19937 rng(5);
    for (int x = 0; x < 20; ++x)
      for (int z = 0; z < 20; ++z) {
        ProbeComponent p;
        p.position = glm::dvec3(2.0 * x, 1.0, -2.0 * z);
        p.radius = 4.0f;
        p.baked = true;
        p.sh = random_sh(rng).c;
        registry.emplace<ProbeComponent>(registry.create(), p);
      }
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (uint32_t i = 0; i < objects; ++i) {
      const ecs::Entity e = registry.create();
      registry.emplace<Transform>(e, Transform{glm::dvec3(8.0 + 24.0 * u(rng), 0.5 + u(rng), -8.0 - 24.0 * u(rng))});
      registry.emplace<WorldTransform>(e);
      registry.emplace<MeshRenderer>(e, MeshRenderer{0, false});
    }
    update_world_transforms(registry);
  }
};

CameraView camera(double yaw) {
  CameraView c;
  const glm::dvec3 eye(20.0, 12.0, 10.0);
  const glm::dvec3 at(20.0 + 4.0 * std::sin(yaw), 0.0, -20.0);
  c.world = glm::inverse(glm::lookAt(eye, at, glm::dvec3(0, 1, 0)));
  c.yfov = 1.2f;
  c.zfar = 200.0f;
  return c;
}

void run(benchmark::State& state, bool turn) {
  const auto objects = static_cast<uint32_t>(state.range(0));
  Field field(objects);
  jobs::SchedulerConfig config;
  config.threads = static_cast<uint32_t>(state.range(1));
  jobs::JobScheduler scheduler(config);
  ExtractionSettings on, off;
  off.ibl = false;
  FrameExtractor with(on), without(off);
  render::FrameDescription frame;
  ExtractionStats stats;
  double ns_on = 0.0, ns_off = 0.0;
  uint64_t lit = 0;
  double yaw = 0.0;
  (void)scheduler.run_main([&] {
    with.extract(scheduler, field.registry, field.trees, camera(yaw), frame, stats);  // warm: storage grown
    without.extract(scheduler, field.registry, field.trees, camera(yaw), frame, stats);
    for (auto _ : state) {
      if (turn) yaw += 1e-3;
      const CameraView c = camera(yaw);
      auto t0 = Clock::now();
      without.extract(scheduler, field.registry, field.trees, c, frame, stats);
      benchmark::ClobberMemory();
      ns_off += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
      t0 = Clock::now();
      with.extract(scheduler, field.registry, field.trees, c, frame, stats);
      benchmark::ClobberMemory();
      ns_on += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
      lit += stats.ibl_objects;
    }
  });
  state.counters["ns_per_object"] = (ns_on - ns_off) / double(lit);
  state.counters["extract_ms_with"] = ns_on * 1e-6 / double(state.iterations());
  state.counters["extract_ms_without"] = ns_off * 1e-6 / double(state.iterations());
  state.counters["objects_lit"] = double(lit) / double(state.iterations());
  state.counters["maps_reused"] = double(stats.ibl_maps_reused);
}

void BM_IblJob(benchmark::State& state) { run(state, true); }
void BM_IblReused(benchmark::State& state) { run(state, false); }
BENCHMARK(BM_IblJob)->ArgsProduct({{1000}, {1, 2}})->ArgNames({"objects", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IblReused)->ArgsProduct({{1000}, {1, 2}})->ArgNames({"objects", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_IblObject(benchmark::State& state) {
  std::mt19937 rng(9);
  std::vector<render::ProbeSite> sites;
  std::vector<render::Sh9> sh;
  for (int x = 0; x < 20; ++x)
    for (int z = 0; z < 20; ++z) sites.push_back({glm::dvec3(2.0 * x, 1.0, -2.0 * z), 4.0f}), sh.push_back(random_sh(rng));
  render::ProbeIndex index;
  index.build(sites);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::mat3 rotation(glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f))));
  uint32_t checksum = 0;
  for (auto _ : state) {
    const glm::dvec3 p(38.0 * u(rng), 1.0, -38.0 * u(rng));
    render::ProbeHit hits[render::kIblProbes + 1];
    const uint32_t n = index.nearest(p, render::kIblProbes + 1, hits);
    const render::ProbeBlend b = render::blend_probes(std::span(hits, n), index);
    render::Sh9 world;
    for (uint32_t i = 0; i < b.count; ++i) {
      render::Sh9 s = sh[b.probe[i]];
      s *= b.weight[i];
      world += s;
    }
    const render::IblMap map = render::encode_ibl_map(render::sh_rotate(world, rotation));
    checksum += map[27];
    benchmark::DoNotOptimize(checksum);
  }
}
BENCHMARK(BM_IblObject)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace halogen::gameplay

BENCHMARK_MAIN();
