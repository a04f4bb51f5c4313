// Local shadow-map cost (issue 5's figure): one shadow-casting spot light over a field of 24
// crates and 600 pebbles, frames built by the real extraction jobs from an ECS level:
//   BM_SpotShadow/mode:0   no shadow (the light alone)
//   BM_SpotShadow/mode:1   shadow map with every object in the light's frustum
//   BM_SpotShadow/mode:2   shadow map with small objects skipped (the talk's default)
// Manual time = GPU time of the lighting pass (which contains the shadow map pass).
//   BM_SunCascades/count:N  the courtyard scene (assets/scenes/sun_courtyard.json) through the
//   ECS and the extraction jobs with N sun cascades (0: the sun casts no shadow); manual time =
//   sun_shadow + lighting passes.
// Run: build/bench/render/shadow_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//        --benchmark_out=shadow_bench.json --benchmark_out_format=json
#include <algorithm>
#include <memory>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/scene_description.h"
#include "halogen/sandbox/level.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen {
namespace {

constexpr uint32_t kW = 1280, kH = 720;

struct World {
  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache{ctx, render::PipelineCache::default_folder()};
  render::DeferredRenderer renderer{ctx, cache, {kW, kH}};
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  std::unique_ptr<render::GpuScene> scene;
  jobs::JobScheduler scheduler{jobs::SchedulerConfig{}};

  void spawn(uint32_t tree, glm::vec3 p) {
    const ecs::Entity e = registry.create();
    registry.emplace<gameplay::Transform>(e, gameplay::Transform{p});
    registry.emplace<gameplay::WorldTransform>(e);
    registry.emplace<gameplay::MeshRenderer>(e, gameplay::MeshRenderer{tree});
  }

  World() {
    render::MaterialAsset m;
    m.metallic = 0.0f;
    const uint32_t mat = render::add_material(asset, m);
    const uint32_t floor = render::add_plane(asset, 40.0f, glm::mat4(1.0f), mat);
    const uint32_t crate = render::add_box(asset, glm::vec3(0.4f), glm::mat4(1.0f), mat);
    const uint32_t pebble = render::add_box(asset, glm::vec3(0.03f), glm::mat4(1.0f), mat);
    asset.instances.clear();
    for (uint32_t mesh : {floor, crate, pebble}) trees.push_back(render::single_mesh_tree(asset, mesh));
    spawn(0, {});
    for (int i = 0; i < 24; ++i) spawn(1, {-5.0f + 2.0f * (i % 6), 0.4f, -6.0f + 2.0f * (i / 6)});
    for (int i = 0; i < 600; ++i) spawn(2, {-6.0f + 0.5f * (i % 25), 0.03f, -7.0f + 0.5f * (i / 25)});
    const ecs::Entity light = registry.create();
    gameplay::Transform t;
    t.position = {0.0f, 7.0f, -2.0f};
    t.rotation = glm::quat_cast(glm::inverse(glm::lookAt(glm::vec3(0.0f), glm::vec3(0.2f, -1.0f, -0.3f), glm::vec3(0, 1, 0))));
    registry.emplace<gameplay::Transform>(light, t);
    registry.emplace<gameplay::WorldTransform>(light);
    gameplay::LightComponent l;
    l.light.type = render::LocalLightType::spot;
    l.light.radius = 14.0f;
    l.light.outer_angle = 0.7f;
    l.light.inner_angle = 0.5f;
    l.light.intensity = 1.5f;
    registry.emplace<gameplay::LightComponent>(light, l);
    gameplay::update_world_transforms(registry);
    scene = renderer.upload(asset);
  }
};

World& world() {
  static World w;
  return w;
}

void BM_SpotShadow(benchmark::State& state) {
  World& w = world();
  const int mode = static_cast<int>(state.range(0));
  w.registry.view<gameplay::LightComponent>().each([&](gameplay::LightComponent& l) { l.light.cast_shadows = mode != 0; });
  gameplay::ExtractionSettings settings;
  settings.shadow_min_object_size = mode == 2 ? 0.02f : 0.0f;
  gameplay::FrameExtractor extractor(settings);
  gameplay::CameraView camera;
  camera.world = glm::inverse(glm::lookAt(glm::vec3(0.0f, 6.0f, 8.0f), glm::vec3(0.0f, 0.0f, -3.0f), glm::vec3(0, 1, 0)));
  camera.aspect = float(kW) / float(kH);
  camera.zfar = 60.0f;
  render::FrameDescription frame;
  gameplay::ExtractionStats stats;
  (void)w.scheduler.run_main([&] { extractor.extract(w.scheduler, w.registry, w.trees, camera, frame, stats); });
  w.renderer.render(frame, *w.scene);  // warm-up
  render::FrameStats last;
  for (auto _ : state) {
    last = w.renderer.render(frame, *w.scene);
    double gpu = 0.0;
    for (const render::PassStats& p : last.passes)
      if (std::string(p.name) == "lighting") gpu = p.gpu_ms;
    state.SetIterationTime(gpu * 1e-3);
  }
  state.counters["shadow_draws"] = double(last.shadow_draws);
  state.counters["objects_small_skipped"] = double(stats.shadow_objects_small);
}
BENCHMARK(BM_SpotShadow)->ArgName("mode")->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_SunCascades(benchmark::State& state) {
  static sandbox::Level level = sandbox::make_level(
      render::load_scene_file(render::asset_path("scenes/sun_courtyard.json")), float(kW) / float(kH));
  static const std::unique_ptr<render::GpuScene> scene = world().renderer.upload(level.asset, &level.lightmaps);
  const auto count = static_cast<uint32_t>(state.range(0));
  level.registry->view<gameplay::SunComponent>().each([&](gameplay::SunComponent& s) {
    s.sun.cast_shadows = count > 0;
    s.sun.cascades.count = std::max(count, 1u);
  });
  gameplay::FrameExtractor extractor;
  render::FrameDescription frame;
  gameplay::ExtractionStats stats;
  (void)world().scheduler.run_main(
      [&] { extractor.extract(world().scheduler, *level.registry, level.trees, level.camera, frame, stats); });
  frame.ambient = level.ambient;
  world().renderer.render(frame, *scene);  // warm-up
  render::FrameStats last;
  std::vector<double> cascade_ms;
  for (auto _ : state) {
    last = world().renderer.render(frame, *scene);
    double gpu = 0.0;
    for (const render::PassStats& p : last.passes) {
      if (std::string(p.name) == "lighting") gpu += p.gpu_ms;
      if (std::string(p.name) == "sun_shadow") {
        gpu += p.gpu_ms;
        cascade_ms.push_back(p.gpu_ms);
      }
    }
    state.SetIterationTime(gpu * 1e-3);
  }
  std::sort(cascade_ms.begin(), cascade_ms.end());
  state.counters["sun_shadow_pass_ms"] = cascade_ms.empty() ? 0.0 : cascade_ms[cascade_ms.size() / 2];
  state.counters["cascade_draws"] = double(last.cascade_draws);
}
BENCHMARK(BM_SunCascades)->ArgName("count")->DenseRange(0, 4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace halogen

BENCHMARK_MAIN();
