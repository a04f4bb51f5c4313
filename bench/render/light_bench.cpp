// Deferred-core benchmarks (issue 4's figures), GPU time from timestamp queries as the
// benchmark's manual time, wall-clock frame time as a counter:
//   BM_GBufferFlightHelmet        the geometry pass alone for FlightHelmet at 1280x720
//   BM_LightGrid64/volumes:1|0    64 small point lights over a floor: the talk's stencil
//                                 volumes + queries + conditional rendering against one
//                                 full-screen pass per light, side by side in one run
//   BM_LightRadius/r              one point light of growing radius: time against lit pixels
//   BM_SunPrePass/stencil:1|0     the sun with and without its stencil pre-pass over a floor
//                                 whose half is sun-occluded
// Run: build/bench/render/light_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=light_bench.json --benchmark_out_format=json
#include <memory>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/cascades.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::render {
namespace {

constexpr uint32_t kW = 1280, kH = 720;

struct Bench {
  Context ctx{ContextDesc{}};
  PipelineCache cache{ctx, PipelineCache::default_folder()};
  DeferredRenderer renderer{ctx, cache, {kW, kH}};
};

Bench& bench() {
  static Bench b;
  return b;
}

double pass_ms(const FrameStats& s, const char* name) {
  for (const PassStats& p : s.passes)
    if (std::string(p.name) == name) return p.gpu_ms;
  return 0.0;
}

// Renders `frame` once to warm up (shader variants are compiled on first use), then once per
// iteration; the manual time is the sum of the named passes' GPU time.
void run_frames(benchmark::State& state, const FrameDescription& frame, const GpuScene& scene,
                std::initializer_list<const char*> passes) {
  Bench& b = bench();
  b.renderer.render(frame, scene);
  double wall = 0.0;
  FrameStats last;
  for (auto _ : state) {
    last = b.renderer.render(frame, scene);
    double gpu = 0.0;
    for (const char* p : passes) gpu += pass_ms(last, p);
    state.SetIterationTime(gpu * 1e-3);
    wall += last.frame_ms;
  }
  state.counters["frame_wall_ms"] = wall / double(state.iterations());
  state.counters["pixels_shaded"] = double(last.pixels_shaded);
}

void BM_GBufferFlightHelmet(benchmark::State& state) {
  Bench& b = bench();
  static const SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  static const std::unique_ptr<GpuScene> scene = b.renderer.upload(asset);
  FrameDescription f = render::smoke_frame(asset, float(kW) / float(kH));
  f.suns.clear();
  run_frames(state, f, *scene, {"geometry"});
}
BENCHMARK(BM_GBufferFlightHelmet)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

struct Floor {
  SceneAsset asset;
  std::unique_ptr<GpuScene> scene;
  Floor() {
    MaterialAsset m;
    m.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.7f;
    add_plane(asset, 40.0f, glm::mat4(1.0f), add_material(asset, m));
    scene = bench().renderer.upload(asset);
  }
  FrameDescription frame(glm::vec3 eye, glm::vec3 target) const {
    FrameDescription f;
    f.view = make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), 0.9f, float(kW) / float(kH), 0.1f,
                       100.0f);
    scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
    return f;
  }
};

const Floor& floor_scene() {
  static const Floor f;
  return f;
}

void BM_LightGrid64(benchmark::State& state) {
  const Floor& fl = floor_scene();
  FrameDescription f = fl.frame({0.0f, 9.0f, 12.0f}, {0.0f, 0.0f, 0.5f});
  for (int z = 0; z < 8; ++z)
    for (int x = 0; x < 8; ++x) {
      LocalLight l;
      l.position = {-7.0f + 2.0f * x, 0.4f, -7.0f + 2.0f * z};
      l.radius = 1.2f;
      l.color = glm::vec3(0.4f + 0.6f * float(x) / 7.0f, 0.8f, 1.0f - 0.5f * float(z) / 7.0f);
      f.lights.push_back(l);
    }
  bench().renderer.settings().lighting = state.range(0) != 0 ? render::LightingMethod::stencil_volumes : render::LightingMethod::full_screen;
  run_frames(state, f, *fl.scene, {"light_query", "lighting"});
  bench().renderer.settings().lighting = render::LightingMethod::stencil_volumes;
}
BENCHMARK(BM_LightGrid64)->ArgName("volumes")->Arg(1)->Arg(0)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_LightRadius(benchmark::State& state) {
  const Floor& fl = floor_scene();
  FrameDescription f = fl.frame({0.0f, 6.0f, 8.0f}, {0.0f, 0.0f, 0.0f});
  LocalLight l;
  l.position = {0.0f, 0.3f, 0.0f};
  l.radius = float(state.range(0)) / 4.0f;
  f.lights.push_back(l);
  run_frames(state, f, *fl.scene, {"light_query", "lighting"});
}
BENCHMARK(BM_LightRadius)->ArgName("radius_x4")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

// The sun over a floor whose left half has sun occlusion 0 (as baking would mark a covered
// area): with the stencil pre-pass the sun shader skips that half. cascades:1 gives the sun its
// four shadow cascades (the real sun shader, 9 PCF taps per pixel).
void BM_SunPrePass(benchmark::State& state) {
  static const struct HalfCovered {
    SceneAsset asset;
    std::unique_ptr<GpuScene> scene;
    HalfCovered() {
      MaterialAsset open_sky, covered;
      open_sky.metallic = covered.metallic = 0.0f;
      covered.sun_occlusion = 0.0f;
      add_plane(asset, 40.0f, glm::translate(glm::mat4(1.0f), {-20.0f, 0.0f, 0.0f}), add_material(asset, covered));
      add_plane(asset, 40.0f, glm::translate(glm::mat4(1.0f), {20.0f, 0.0f, 0.0f}), add_material(asset, open_sky));
      scene = bench().renderer.upload(asset);
    }
  } half;
  FrameDescription f;
  f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0, 6, 10), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0))), 0.9f,
                     float(kW) / float(kH), 0.1f, 100.0f);
  half.scene->append_draws(half.asset, glm::mat4(1.0f), f.opaque);
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
  sun.cast_shadows = state.range(1) != 0;
  f.suns.push_back(sun);
  if (sun.cast_shadows) {
    f.sun_shadow = compute_sun_shadow(f.view, sun, 0, f.origin);
    for (uint32_t c = 0; c < f.sun_shadow.count; ++c) f.sun_shadow.parts[c] = f.opaque;
  }
  bench().renderer.settings().sun_stencil = state.range(0) != 0;
  run_frames(state, f, *half.scene, {"lighting"});
  const FrameStats s = bench().renderer.render(f, *half.scene);
  state.counters["sun_marked_pixels"] = double(s.sun_marked_pixels);
  bench().renderer.settings().sun_stencil = true;
}
BENCHMARK(BM_SunPrePass)->ArgNames({"stencil", "cascades"})->Args({1, 0})->Args({0, 0})->Args({1, 1})->Args({0, 1})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace halogen::render

BENCHMARK_MAIN();
