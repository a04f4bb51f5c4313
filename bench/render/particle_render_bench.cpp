// The particle pass's fill-rate claim (issue 22; the talk: "lower resolution rendering available
// for fill-rate intensive effects, half and quarter screen size"): a bank of smoke filling the
// view in front of a lit wall, 2,000 large alpha-blended puffs and 500 additive sparks, rendered
// at particle_resolution 1, 2 and 4. Per setting: the median over `--frames` frames of the
// particle passes' GPU time (particle_depth + particles + particle_composite) and of the whole
// frame, and the mean FLIP of the frame against the full-size one.
// Run: build/bench/render/particle_render_bench --frames 15 --out bench/render/results/particle_render_bench.json
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/context.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"

using namespace halogen;

int main(int argc, char** argv) {
  CLI::App app{"particle_render_bench: the particle passes at full, half and quarter resolution"};
  int frames = 15;
  uint32_t width = 640, height = 360;
  std::string out;
  app.add_option("--frames", frames, "frames timed per setting")->check(CLI::Range(1, 200));
  app.add_option("--width", width)->check(CLI::Range(16u, 4096u));
  app.add_option("--height", height)->check(CLI::Range(16u, 4096u));
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);

  ecs::Registry registry;
  auto emitter = [&](gameplay::ParticleEmitterSettings s, glm::dvec3 at) {
    const ecs::Entity e = registry.create();
    registry.emplace<gameplay::Transform>(e, gameplay::Transform{at});
    registry.emplace<gameplay::WorldTransform>(e);
    gameplay::ParticleEmitterComponent c;
    c.settings = s;
    registry.emplace<gameplay::ParticleEmitterComponent>(e, c);
  };
  for (int i = 0; i < 4; ++i) {  // the smoke bank: four emitters across the view, at their caps
    gameplay::ParticleEmitterSettings smoke = gameplay::emitter_preset("smoke", "bench");
    smoke.max_particles = 500;
    smoke.burst = 500;
    smoke.rate = 500.0f / smoke.lifetime;
    smoke.velocity = glm::vec3(0.0f, 0.5f, 0.0f);
    smoke.spread = 1.2f;
    smoke.seed = uint32_t(i + 1);
    emitter(smoke, {-3.0 + 2.0 * i, 0.3, -1.0});
  }
  gameplay::ParticleEmitterSettings sparks = gameplay::emitter_preset("sparks", "bench");
  sparks.max_particles = sparks.burst = 500;
  sparks.rate = 500.0f / sparks.lifetime;
  sparks.velocity = glm::vec3(0.0f, 3.0f, 0.0f);
  emitter(sparks, {0.0, 0.5, 0.0});
  const ecs::Entity lamp = registry.create();
  registry.emplace<gameplay::Transform>(lamp, gameplay::Transform{glm::dvec3(0.0, 2.5, 1.0)});
  registry.emplace<gameplay::WorldTransform>(lamp);
  gameplay::LightComponent l;
  l.light.radius = 8.0f;
  l.light.intensity = 2.0f;
  registry.emplace<gameplay::LightComponent>(lamp, l);
  gameplay::update_world_transforms(registry);

  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  gameplay::ParticleSystem system;
  gameplay::FrameExtractor extractor;
  gameplay::CameraView camera;
  camera.world = glm::inverse(glm::lookAt(glm::dvec3(0.0, 1.5, 6.0), glm::dvec3(0.0, 1.5, -2.0), glm::dvec3(0, 1, 0)));
  camera.aspect = float(width) / float(height);
  render::FrameDescription frame;
  gameplay::ExtractionStats stats;
  if (!jobs.run_main([&] {
         for (int t = 0; t < 120; ++t) system.update(jobs, registry, 1.0f / 60.0f);
         extractor.extract(jobs, registry, {}, camera, frame, stats);
       }).ok())
    return 1;

  render::Context ctx{render::ContextDesc{}};
  render::PipelineCache cache(ctx, "");
  render::DeferredRenderer renderer(ctx, cache, {width, height});
  render::SceneAsset asset;
  render::MaterialAsset wall;
  wall.base_color = glm::vec4(0.5f, 0.48f, 0.45f, 1.0f);
  const uint32_t m = render::add_material(asset, wall);
  render::add_plane(asset, 30.0f, glm::mat4(1.0f), m);
  render::add_box(asset, {8.0f, 4.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 4.0f, -4.0f}), m);
  const auto scene = renderer.upload(asset);
  scene->append_draws(asset, glm::translate(glm::mat4(1.0f), -glm::vec3(frame.origin)), frame.opaque);

  std::printf("%u particles, %zu batches, %ux%u\n", stats.particles, frame.particles.size(), width, height);
  std::printf("%-10s %12s %12s %10s\n", "resolution", "particle ms", "frame ms", "FLIP");
  nlohmann::json rows = nlohmann::json::array();
  render::HostImage full;
  for (uint32_t r : {1u, 2u, 4u}) {
    renderer.settings().particle_resolution = r;
    renderer.render(frame, *scene);  // warm: pipelines, targets
    std::vector<double> particle_ms, frame_ms;
    for (int i = 0; i < frames; ++i) {
      const render::FrameStats s = renderer.render(frame, *scene);
      particle_ms.push_back(bench::pass_ms(s, "particle_depth") + bench::pass_ms(s, "particles") +
                            bench::pass_ms(s, "particle_composite"));
      double total = 0.0;
      for (const render::PassStats& p : s.passes) total += p.recorded ? p.gpu_ms : 0.0;
      frame_ms.push_back(total);
    }
    const render::HostImage image = renderer.read_output();
    if (r == 1) full = image;
    const double flip = r == 1 ? 0.0 : render::flip(full, image).mean;
    const double pm = bench::median(particle_ms), fm = bench::median(frame_ms);
    std::printf("%-10u %12.2f %12.2f %10.5f\n", r, pm, fm, flip);
    rows.push_back({{"particle_resolution", r}, {"particle_gpu_ms", pm}, {"frame_gpu_ms", fm}, {"flip_mean", flip},
                    {"particles", stats.particles}, {"width", width}, {"height", height}, {"frames", frames}});
  }
  if (!out.empty()) std::ofstream(out) << rows.dump(2) << "\n";
  return 0;
}
