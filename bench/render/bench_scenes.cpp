#include "bench_scenes.h"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::bench {

Scene sandbox_scene(const std::string& name, const std::string& replay_file, uint64_t tick) {
  const std::string path = std::string(HALOGEN_TEST_REPLAY_DIR) + "/" + replay_file;
  const sandbox::Replay replay = sandbox::load_replay(path);
  sandbox::Level level = sandbox::load_replay_level(replay, path, 16.0f / 9.0f);
  Scene s;
  s.name = name;
  s.asset = level.asset;
  s.decals = level.decals;
  s.lightmaps = level.lightmaps;
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  sandbox::Game game(std::move(level), jobs, replay.tick_seconds);
  const jobs::JobStatus status = jobs.run_main([&] {
    for (uint64_t t = 0; t < tick && t < replay.inputs.size(); ++t) game.tick(replay.inputs[t]);
    game.extract_tick(16.0f / 9.0f, s.frame);
    for (float size : {0.0f, 0.05f, 0.1f}) {
      gameplay::ExtractionSettings es;
      es.shadow_min_object_size = size;
      game.set_extraction_settings(es);
      game.extract_tick(16.0f / 9.0f, s.by_shadow_min_size[size]);
    }
  });
  if (!status.ok()) throw std::runtime_error(std::string("replay job failed: ") + status.message);
  s.asset.instances.clear();  // the frame's display lists already place everything
  return s;
}

Scene helmet_scene() {
  Scene s;
  s.name = "flighthelmet";
  s.asset = render::load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  s.complete = [](const Scene& scene, const render::GpuScene&, FrameDescription& f) {
    f = render::smoke_frame(scene.asset, 16.0f / 9.0f);
  };
  return s;
}

Scene lod_field_scene() {
  Scene s;
  s.name = "lod_field";
  const render::SceneAsset helmet = render::load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  s.asset = helmet;
  s.asset.instances.clear();
  std::vector<render::DrawTree> trees;
  for (uint32_t m = 0; m < helmet.meshes.size(); ++m)
    trees.push_back(render::make_lod_tree(s.asset, m, {0.5f, 0.25f, 0.1f}, {0.3f, 0.15f, 0.07f, 0.0f}));
  const glm::mat4 camera = glm::inverse(glm::lookAt(glm::vec3(0.0f, 0.4f, 1.3f), glm::vec3(0.0f, 0.25f, -6.0f), glm::vec3(0, 1, 0)));
  FrameDescription base;
  base.view = render::make_view(camera, 0.8f, 16.0f / 9.0f, 0.05f, 60.0f);
  render::DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.45f));
  sun.intensity = 2.0f;
  base.suns.push_back(sun);
  base.ambient = glm::vec3(0.08f);
  base.background = glm::vec3(0.3f, 0.35f, 0.4f);
  auto frame_with_bias = [&](float bias) {
    FrameDescription f = base;
    render::DrawContext ctx;
    ctx.eye = glm::vec3(camera[3]);
    ctx.proj_scale_y = std::abs(f.view.proj[1][1]);
    ctx.lod_bias = bias;
    for (int k = 0; k < 10; ++k) {
      const glm::mat4 at = glm::translate(glm::mat4(1.0f), {k % 2 ? 0.45f : -0.45f, 0.0f, -1.2f * float(k)});
      for (const render::InstanceAsset& inst : helmet.instances)
        render::evaluate_draw_tree(trees[inst.mesh], at * inst.world, at * inst.world, ctx, f.opaque);
    }
    return f;
  };
  s.frame = frame_with_bias(1.0f);
  for (float bias : {0.5f, 2.0f, kReferenceLodBias}) s.by_lod_bias[bias] = frame_with_bias(bias);
  return s;
}

Scene light_grid_scene() {
  Scene s;
  s.name = "light_grid_64";
  render::MaterialAsset m;
  m.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  m.metallic = 0.0f;
  m.roughness = 0.7f;
  render::add_plane(s.asset, 20.0f, glm::mat4(1.0f), render::add_material(s.asset, m));
  s.frame.view = render::make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 9.0f, 12.0f), glm::vec3(0.0f, 0.0f, 0.5f), glm::vec3(0, 1, 0))),
                                   0.9f, 16.0f / 9.0f, 0.1f, 60.0f);
  s.frame.ambient = glm::vec3(0.02f);
  for (int z = 0; z < 8; ++z)
    for (int x = 0; x < 8; ++x) {
      render::LocalLight l;
      l.position = {-7.0f + 2.0f * float(x), 0.4f, -7.0f + 2.0f * float(z)};
      l.radius = 1.2f;
      l.color = {0.3f + 0.7f * float(x) / 7.0f, 0.3f + 0.7f * float(z) / 7.0f, 1.0f - 0.6f * float(x) / 7.0f};
      l.intensity = 1.5f;
      s.frame.lights.push_back(l);
    }
  s.complete = [](const Scene& scene, const render::GpuScene& gpu, FrameDescription& f) {
    gpu.append_draws(scene.asset, glm::mat4(1.0f), f.opaque);
  };
  return s;
}

}  // namespace halogen::bench
