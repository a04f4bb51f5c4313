// The display list's order on the device (issue 19): the sandbox level at 640x360 from three
// views (the yard at the player's start, inside the hall, the hall's crate rows from its door),
// extracted in the objects' order and nearest first (ExtractionSettings::front_to_back), the
// geometry pass's GPU time (timestamp queries) side by side per iteration, so the ratio shares
// the machine's load. The level as the sandbox draws it: BC3 lightmaps, IBL on the rest.
// Run: build/bench/sandbox/draw_order_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/sandbox/results/draw_order_bench.json --benchmark_out_format=json
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/spu_jobs/scheduler.h"
#include "geometry_timing.h"

namespace halogen::sandbox {
namespace {

constexpr uint32_t kW = 640, kH = 360;
constexpr int kViews = 3;
const char* const kViewNames[kViews] = {"yard", "hall", "crates"};

struct Rig {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, ""};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
  jobs::JobScheduler jobs;
  std::unique_ptr<render::GpuScene> scene;
  render::FrameDescription frames[kViews][2];  // [view][front to back]
  Rig() {
    Level level = load_level(render::asset_path("levels/industrial.json"), float(kW) / float(kH));
    if (!level.decals.kinds.empty()) renderer.set_decals(level.decals);
    scene = renderer.upload(level.asset, &level.lightmaps, render::LightmapFormat::yuv_bc3);
    Game game(std::move(level), jobs);
    (void)jobs.run_main([&] {
      game.tick();
      for (int sorted = 0; sorted < 2; ++sorted) {
        gameplay::ExtractionSettings s = game.extraction_settings();
        s.front_to_back = sorted == 1;
        game.set_extraction_settings(s);
        for (int v = 0; v < kViews; ++v) {
          if (v == 1) game.place_player(glm::vec3(-8.0f, 0.0f, -22.0f), 0.6f, -0.1f);
          if (v == 2) game.place_player(glm::vec3(1.0f, 0.0f, -7.0f), 0.0f, -0.15f);
          game.extract_tick(float(kW) / float(kH), frames[v][sorted], float(kH));
        }
        game.place_player(glm::vec3(0.0f, 0.0f, 12.0f), 0.0f, 0.0f);
      }
    });
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

void run(benchmark::State& state) {
  Rig& r = rig();
  const int sorted = int(state.range(0)), view = int(state.range(1));
  const render::FrameDescription& frame = r.frames[view][sorted];
  const double frame_ms = time_geometry_pass(state, r.renderer, frame, *r.scene);
  state.SetLabel(std::string(sorted ? "front_to_back " : "object_order ") + kViewNames[view]);
  state.counters["frame_ms"] = frame_ms;
  state.counters["parts"] = double(frame.opaque.size());
}
BENCHMARK(run)
    ->Name("BM_GeometryPassOrder")
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->ArgNames({"front_to_back", "view"})
    ->UseManualTime()
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace halogen::sandbox

BENCHMARK_MAIN();
