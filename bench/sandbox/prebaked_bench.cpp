// The pre-baked light's cost on the device (issue 21's figures): the sandbox level from two
// views (the yard at the player's start, the hall inside), the geometry pass's GPU time
// (timestamp queries) with
//   ambient        neither lightmaps nor IBL (the ambient term on every surface)
//   ibl_map        the probes' IBL on every object, the talk's 8x8 map per object (no lightmaps)
//   ibl_sh         the same, the nine coefficients evaluated per pixel
//   lightmap_bc3   lightmaps on the level's boxes (the talk's YUV in BC3), the IBL on the rest
//   lightmap_half  the same with half-float lightmaps
// all five in one run, side by side per iteration (so their ratios share the machine's load).
// Reported time: the geometry pass's GPU milliseconds (manual time); counters: the frame's,
// and the lightmap pages' bytes on the device.
// Run: build/bench/sandbox/prebaked_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=bench/sandbox/results/prebaked_bench.json --benchmark_out_format=json
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/spu_jobs/scheduler.h"
#include "geometry_timing.h"

namespace halogen::sandbox {
namespace {

constexpr uint32_t kW = 640, kH = 360;
enum Config { kAmbient, kIblMap, kIblSh, kLightmapBc3, kLightmapHalf, kConfigs };
const char* const kNames[kConfigs] = {"ambient", "ibl_map", "ibl_sh", "lightmap_bc3", "lightmap_half"};

struct Rig {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, ""};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
  jobs::JobScheduler jobs;
  std::unique_ptr<render::GpuScene> scenes[3];  // no lightmaps, BC3, half
  render::FrameDescription frames[2][2];         // [view][lightmapped]
  Rig() {
    for (int lightmapped = 0; lightmapped < 2; ++lightmapped) {
      Level level = load_level(render::asset_path("levels/industrial.json"), float(kW) / float(kH));
      if (!lightmapped) {
        if (!level.decals.kinds.empty()) renderer.set_decals(level.decals);
        level.lightmap_bindings.clear();  // every object takes the IBL
        scenes[0] = renderer.upload(level.asset);
      } else {
        scenes[1] = renderer.upload(level.asset, &level.lightmaps, render::LightmapFormat::yuv_bc3);
        scenes[2] = renderer.upload(level.asset, &level.lightmaps, render::LightmapFormat::half_float);
      }
      Game game(std::move(level), jobs);
      (void)jobs.run_main([&] {
        game.tick();
        for (int v = 0; v < 2; ++v) {
          if (v == 1) game.place_player(glm::vec3(-8.0f, 0.0f, -22.0f), 0.6f, -0.1f);  // inside the hall
          game.extract_tick(float(kW) / float(kH), frames[v][lightmapped], float(kH));
        }
      });
    }
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

void run(benchmark::State& state) {
  Rig& r = rig();
  const int config = int(state.range(0)), view = int(state.range(1));
  const bool lightmapped = config == kLightmapBc3 || config == kLightmapHalf;
  render::FrameDescription frame = r.frames[view][lightmapped];
  if (config == kAmbient) {
    frame.ibl_maps.clear();
    frame.ibl_sh.clear();
    for (render::DrawPart& p : frame.opaque) p.ibl = render::kNoIbl;
    for (render::DrawPart& p : frame.weapon) p.ibl = render::kNoIbl;
  }
  const render::GpuScene& scene = *r.scenes[config == kLightmapBc3 ? 1 : config == kLightmapHalf ? 2 : 0];
  r.renderer.settings().ibl_map = config != kIblSh;
  const double frame_ms = time_geometry_pass(state, r.renderer, frame, scene);
  state.SetLabel(std::string(kNames[config]) + (view == 0 ? " yard" : " hall"));
  state.counters["frame_ms"] = frame_ms;
  state.counters["ibl_maps"] = double(frame.ibl_maps.size());
  state.counters["lightmap_bytes"] =
      scene.lightmaps() ? double(scene.lightmaps()->page_bytes) : 0.0;
}
BENCHMARK(run)
    ->Name("BM_GeometryPass")
    ->ArgsProduct({{kAmbient, kIblMap, kIblSh, kLightmapBc3, kLightmapHalf}, {0, 1}})
    ->ArgNames({"config", "view"})
    ->UseManualTime()
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace halogen::sandbox

BENCHMARK_MAIN();
