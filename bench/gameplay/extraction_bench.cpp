// Extraction cost: FrameExtractor::extract over a field of 10 000 boxes (a third of them in
// view) and 256 point lights, on a 1- and a 2-worker scheduler, as the frame's extraction job
// runs it (threads:1 is also what callgrind counts: valgrind runs one thread at a time).
//   BM_Extract/moving:0   every object still: each is placed (made relative to the camera in
//                         double), culled, and the visible ones' DrawTrees walked
//   BM_Extract/moving:1   every object moved during the last tick and the frame lies half-way
//                         between ticks: each is interpolated too (in double), twice (display
//                         and motion-vector origin)
// Timed with steady_clock inside the loop (fibers make CPU time meaningless); counter
// us_per_1k_objects. Written against the API common to before and after camera-relative
// frames, so the same file measures both builds side by side (docs/BENCHMARKS.md).
// Run: build/bench/gameplay/extraction_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/gameplay/results/extraction_bench.json --benchmark_out_format=json
#include <chrono>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSide = 100;  // kSide^2 boxes, 2 m apart

struct Field {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  std::vector<ecs::Entity> boxes;

  Field() {
    render::MaterialAsset grey;
    const uint32_t box = render::add_box(asset, glm::vec3(0.4f), glm::mat4(1.0f), render::add_material(asset, grey));
    asset.instances.clear();
    trees.push_back(render::single_mesh_tree(asset, box));
    for (int z = 0; z < kSide; ++z)
      for (int x = 0; x < kSide; ++x) {
        const ecs::Entity e = registry.create();
        Transform t;
        t.position = glm::vec3(2.0f * float(x - kSide / 2), 0.4f, -2.0f * float(z));
        registry.emplace<Transform>(e, t);
        registry.emplace<WorldTransform>(e);
        registry.emplace<MeshRenderer>(e, MeshRenderer{0});
        boxes.push_back(e);
      }
    for (int i = 0; i < 256; ++i) {
      const ecs::Entity e = registry.create();
      Transform t;
      t.position = glm::vec3(float((i * 37) % 200 - 100), 1.5f, -float((i * 53) % 200));
      registry.emplace<Transform>(e, t);
      registry.emplace<WorldTransform>(e);
      LightComponent l;
      l.light.radius = 4.0f;
      registry.emplace<LightComponent>(e, l);
    }
    update_world_transforms(registry);
  }

  // Every box moves a centimetre: this tick's WorldTransform differs from the last.
  void move_all() {
    registry.advance_frame();
    for (ecs::Entity e : boxes) registry.write<Transform>(e).position.y += 0.01f;
    update_world_transforms(registry);
  }
};

void BM_Extract(benchmark::State& state) {
  const bool moving = state.range(0) != 0;
  Field field;
  if (moving) field.move_all();
  jobs::JobScheduler jobs(jobs::SchedulerConfig{.threads = uint32_t(state.range(1))});
  FrameExtractor extractor;
  CameraView camera;
  camera.world = glm::inverse(glm::lookAt(glm::vec3(0.0f, 6.0f, 10.0f), glm::vec3(0.0f, 0.0f, -40.0f), glm::vec3(0, 1, 0)));
  camera.zfar = 120.0f;
  camera.tick_alpha = moving ? 0.5f : 1.0f;
  render::FrameDescription frame;
  ExtractionStats stats;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const jobs::JobStatus s = jobs.run_main([&] {
      extractor.extract(jobs, field.registry, field.trees, camera, frame, stats);
    });
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(t);
    seconds += t;
    if (!s.ok()) state.SkipWithError("extraction failed");
  }
  state.counters["objects"] = double(stats.objects);
  state.counters["drawn"] = double(stats.draw_parts);
  state.counters["us_per_1k_objects"] = 1e6 * seconds / double(state.iterations()) / (double(stats.objects) / 1000.0);
}
BENCHMARK(BM_Extract)
    ->ArgNames({"moving", "threads"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace halogen::gameplay

BENCHMARK_MAIN();
