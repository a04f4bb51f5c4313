// The pre-baked light's error against the ground truth (issue 21's accuracy figures), in the
// Cornell box of boxes (assets/scenes/cornell_boxes.json, 160x120), the truth's indirect light
// path-traced (512 paths a pixel, bake/ground_truth.h):
//   lightmaps   per texel density (texels a metre) and form (BC3, half): the mean FLIP of the
//               lightmapped frame, the pages' bytes on the device, the bake's time
// (The error against probe spacing, for an object the bake did not see, is not measured yet.)
// Run: build/bench/render/prebaked_error_bench --out bench/render/results/prebaked_error_bench.json
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halogen/bake/baked_level.h"
#include "halogen/bake/ground_truth.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

using namespace halogen;
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kW = 160, kH = 120;

// Every part of every instance, naming its lightmap part when `set` has one.
render::FrameDescription room_frame(const render::LoadedScene& scene, const render::GpuScene& gpu,
                                    const render::LightmapSet* set) {
  render::FrameDescription f = render::frame_for_scene(scene, float(kW) / float(kH));
  f.opaque.clear();
  for (std::size_t i = 0; i < scene.asset.instances.size(); ++i) {
    render::SceneAsset one = scene.asset;
    one.instances = {scene.asset.instances[i]};
    const std::size_t first = f.opaque.size();
    gpu.append_draws(one, glm::mat4(1.0f), f.opaque);
    if (set)
      for (std::size_t p = first; p < f.opaque.size(); ++p)
        for (std::size_t k = 0; k < set->parts.size(); ++k)
          if (set->parts[k].instance == i && set->parts[k].primitive == p - first) f.opaque[p].lightmap = int32_t(k);
  }
  return f;
}

bake::GroundTruth truth(jobs::JobScheduler& jobs, const bake::TraceScene& traced, const render::FrameDescription& f,
                        uint32_t paths) {
  bake::GroundTruthSettings gs;
  gs.width = kW;
  gs.height = kH;
  gs.visibility = bake::Visibility::casting_lights;
  gs.indirect_samples = paths;
  return bake::render_ground_truth(jobs, traced, f, gs);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prebaked_error_bench: lightmap error against the ground truth"};
  std::string out = "bench/render/results/prebaked_error_bench.json";
  uint32_t truth_paths = 512, lightmap_samples = 128;
  app.add_option("--out", out, "JSON results");
  app.add_option("--truth-paths", truth_paths, "indirect paths per pixel of the ground truth");
  app.add_option("--lightmap-samples", lightmap_samples, "paths per lightmap texel");
  CLI11_PARSE(app, argc, argv);

  const fs::path dir = fs::temp_directory_path() / "halogen_prebaked_error_bench";
  fs::create_directories(dir);
  const std::string room = (dir / "room.json").string();
  fs::copy_file(render::asset_path("scenes/cornell_boxes.json"), room, fs::copy_options::overwrite_existing);
  const render::LoadedScene scene = render::load_scene_file(room);
  const bake::LevelBake lb = bake::prepare_level_bake(room, bake::level_probe_settings());
  const bake::TraceScene traced(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
  jobs::JobScheduler jobs;
  render::Context ctx(render::ContextDesc{});
  render::PipelineCache cache(ctx, "");
  render::DeferredRenderer renderer(ctx, cache, {kW, kH});
  nlohmann::json result;

  // Lightmaps against texel density and form.
  const auto plain = renderer.upload(scene.asset);
  const bake::GroundTruth room_truth = truth(jobs, traced, room_frame(scene, *plain, nullptr), truth_paths);
  const render::HostImage room_reference = room_truth.display_image();
  for (float density : {3.0f, 6.0f, 12.0f, 24.0f}) {
    bake::LightmapSettings lm = bake::level_lightmap_settings();
    lm.texels_per_metre = density;
    lm.samples = lightmap_samples;
    lm.parts = lb.lightmap_parts;
    const bake::Lightmap map = bake::bake_lightmap(jobs, traced, lb.lights, lm);
    bake::write_lightmap_files(lb.lightmap_stem, map, bake::lightmap_content_hash(lb.scene.asset, lb.lights, lm), lm);
    const bake::LevelLightmaps loaded = bake::load_level_lightmaps(scene);
    for (render::LightmapFormat form : {render::LightmapFormat::yuv_bc3, render::LightmapFormat::half_float}) {
      const auto gpu = renderer.upload(scene.asset, &loaded.set, form);
      renderer.render(room_frame(scene, *gpu, &loaded.set), *gpu);
      const render::HostImage img = renderer.read_output();
      if (density == 12.0f && form == render::LightmapFormat::yuv_bc3) {
        render::write_image(img, (fs::path(out).parent_path() / "prebaked_error_lightmapped.png").string());
        render::write_image(room_reference, (fs::path(out).parent_path() / "prebaked_error_truth.png").string());
      }
      const render::FlipResult e = render::flip(room_reference, img);
      nlohmann::json row{{"texels_per_metre", density}, {"form", std::string(render::lightmap_format_name(form))},
                         {"flip_mean", e.mean}, {"flip_p99", e.p99}, {"bytes", gpu->lightmaps()->page_bytes},
                         {"bake_seconds", map.seconds}, {"page_size", loaded.set.page_size}};
      std::printf("lightmap %5.1f texels/m %-10s FLIP %.4f (p99 %.3f) %8zu bytes, bake %.2f s\n", density,
                  std::string(render::lightmap_format_name(form)).c_str(), e.mean, e.p99, gpu->lightmaps()->page_bytes,
                  map.seconds);
      result["lightmaps"].push_back(row);
    }
  }

  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(fs::path(out).parent_path());
  std::ofstream(out) << result.dump(2) << "\n";
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
