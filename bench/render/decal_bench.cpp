// Decal and weapon pass costs at 1280x720 (issue 7's figures), on a wall seen head-on with the
// level's decal set (assets/decals):
//   BM_DecalPass/decals:N/mixed:M  N decals of 0.4 m scattered over the wall, oldest first;
//                          M = 1: the four kinds in turn (a draw per run of decals sharing a
//                          blend constant), M = 0: bullet holes only (one instanced draw);
//                          manual time = the decals pass's GPU time. N = 0 records no decal
//                          pass (its time is 0), so the per-decal cost is time / N.
//   BM_WeaponPass          the view-model (a 0.1 x 0.1 x 0.5 m gun, two lights reach it);
//                          manual time = the weapon pass's GPU time; counters: the lighting
//                          pass's median GPU time with and without the gun, rendered in turn.
// Run: build/bench/render/decal_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=decal_bench.json --benchmark_out_format=json
#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/context.h"
#include "halogen/render/decal_set.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"

namespace halogen {
namespace {

constexpr uint32_t kW = 1280, kH = 720;

struct Bench {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, render::PipelineCache::default_folder()};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
  render::SceneAsset asset;
  uint32_t gun = 0;
  std::unique_ptr<render::GpuScene> scene;
  render::FrameDescription frame;
  glm::mat4 camera{1.0f};

  Bench() {
    render::MaterialAsset m;
    m.metallic = 0.0f;
    m.roughness = 0.6f;
    m.base_color = glm::vec4(0.55f, 0.53f, 0.5f, 1.0f);
    const uint32_t mat = render::add_material(asset, m);
    render::add_box(asset, {8.0f, 4.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 2.0f, -4.0f}), mat);
    gun = render::add_box(asset, {0.05f, 0.05f, 0.25f}, glm::mat4(1.0f), mat);
    asset.instances.pop_back();
    scene = renderer.upload(asset);
    renderer.set_decals(render::load_decal_set(render::asset_path("decals/decals.json")));
    camera = glm::inverse(glm::lookAt(glm::vec3(0.0f, 2.0f, 1.0f), glm::vec3(0.0f, 2.0f, -4.0f), glm::vec3(0, 1, 0)));
    frame.view = render::make_view(camera, 1.0f, float(kW) / float(kH), 0.1f, 50.0f);
    frame.ambient = glm::vec3(0.1f);
    scene->append_draws(asset, glm::mat4(1.0f), frame.opaque);
    render::LocalLight a;
    a.position = {-1.0f, 2.5f, -3.0f};
    a.radius = 5.0f;
    render::LocalLight b = a;
    b.position = {0.3f, 1.9f, 0.4f};  // beside the gun
    b.radius = 1.0f;
    frame.lights = {a, b};
  }
};

Bench& bench() {
  static Bench b;
  return b;
}

double pass_ms(const render::FrameStats& stats, const char* name) {
  for (const render::PassStats& p : stats.passes)
    if (std::string(p.name) == name) return p.gpu_ms;
  return 0.0;
}

void BM_DecalPass(benchmark::State& state) {
  Bench& b = bench();
  render::FrameDescription f = b.frame;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-4.0f, 4.0f), y(0.5f, 3.5f);
  const int n = static_cast<int>(state.range(0));
  const bool mixed = state.range(1) != 0;
  for (int i = 0; i < n; ++i) {
    glm::mat4 box(1.0f);
    box[0] = glm::vec4(0.4f, 0.0f, 0.0f, 0.0f);
    box[1] = glm::vec4(0.0f, 0.4f, 0.0f, 0.0f);
    box[2] = glm::vec4(0.0f, 0.0f, 0.2f, 0.0f);
    box[3] = glm::vec4(x(rng), y(rng), -3.8f, 1.0f);
    f.decals.push_back({box, mixed ? static_cast<uint32_t>(i % 4) : 0u, 1.0f});
  }
  b.renderer.render(f, *b.scene);  // warm-up
  render::FrameStats last;
  for (auto _ : state) {
    last = b.renderer.render(f, *b.scene);
    state.SetIterationTime(pass_ms(last, "decals") * 1e-3);
  }
  state.counters["decals"] = double(last.decals);
  state.counters["draws"] = double(last.decal_draws);
  state.counters["frame_ms"] = last.frame_ms;
}
BENCHMARK(BM_DecalPass)->ArgNames({"decals", "mixed"})->ArgsProduct({{0, 10, 100, 1000}, {0, 1}})->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

// Both frames, with and without the gun, rendered in turn in every iteration, so the lighting
// pass's two times are measured side by side (the machine's load drifts between benchmarks).
void BM_WeaponPass(benchmark::State& state) {
  Bench& b = bench();
  const render::FrameDescription without = b.frame;
  render::FrameDescription with = b.frame;
  render::DrawPart gun;
  gun.primitive = b.gun;
  gun.material = b.scene->primitives()[b.gun].material;
  gun.world = gun.prev_world = b.camera * glm::translate(glm::mat4(1.0f), {0.12f, -0.1f, -0.4f});
  with.weapon.push_back(gun);
  b.renderer.render(with, *b.scene);  // warm-up
  std::vector<double> lighting_without, lighting_with;
  render::FrameStats last;
  for (auto _ : state) {
    lighting_without.push_back(pass_ms(b.renderer.render(without, *b.scene), "lighting"));
    last = b.renderer.render(with, *b.scene);
    lighting_with.push_back(pass_ms(last, "lighting"));
    state.SetIterationTime(pass_ms(last, "weapon") * 1e-3);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  state.counters["lighting_without_ms"] = median(lighting_without);
  state.counters["lighting_with_ms"] = median(lighting_with);
  state.counters["weapon_lights"] = double(last.weapon_lights);
}
BENCHMARK(BM_WeaponPass)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace halogen

BENCHMARK_MAIN();
