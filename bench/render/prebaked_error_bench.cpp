// The pre-baked light's error against the ground truth (issue 21's accuracy figures), in the
// Cornell box of boxes (assets/scenes/cornell_boxes.json, 160x120), the truth's indirect light
// path-traced (512 paths a pixel, bake/ground_truth.h):
//   lightmaps   per texel density (texels a metre) and form (BC3, half): the mean FLIP of the
//               lightmapped frame, the pages' bytes on the device, the bake's time
//   probes      a sphere standing in the lightmapped room (a dynamic object: not in the bake),
//               lit by its IBL from a grid of probes at each spacing: the mean FLIP over the
//               sphere's pixels against the truth with the sphere in the scene, for the 8x8 map
//               and the nine coefficients
// Run: build/bench/render/prebaked_error_bench --out bench/render/results/prebaked_error_bench.json
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "halogen/bake/baked_level.h"
#include "halogen/bake/ground_truth.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/probes.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/ibl.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

using namespace halogen;
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kW = 160, kH = 120;
const glm::vec3 kSphereAt(0.35f, 0.95f, 0.45f);
constexpr float kSphereRadius = 0.22f;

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
  CLI::App app{"prebaked_error_bench: lightmap and probe error against the ground truth"};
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

  // Probes against spacing, for a sphere the bake did not see.
  render::SceneAsset with_sphere = scene.asset;
  render::MaterialAsset white;
  white.base_color = glm::vec4(0.75f, 0.75f, 0.72f, 1.0f);
  white.metallic = 0.0f;
  white.roughness = 1.0f;
  render::add_sphere(with_sphere, kSphereRadius, 24, 48,
                                                  glm::translate(glm::mat4(1.0f), kSphereAt),
                                                  render::add_material(with_sphere, white));
  const bake::TraceScene traced_sphere(with_sphere, bake::TraceScene::instance_parts(with_sphere));
  // The room lightmapped (12 texels a metre) around the sphere, so the pixels around it are what
  // the truth has there (FLIP weighs a pixel by its neighbourhood).
  bake::LightmapSettings room_lm = bake::level_lightmap_settings();
  room_lm.texels_per_metre = 12.0f;
  room_lm.samples = lightmap_samples;
  room_lm.parts = lb.lightmap_parts;
  const bake::Lightmap room_map = bake::bake_lightmap(jobs, traced, lb.lights, room_lm);
  bake::write_lightmap_files(lb.lightmap_stem, room_map, bake::lightmap_content_hash(lb.scene.asset, lb.lights, room_lm), room_lm);
  const bake::LevelLightmaps room_loaded = bake::load_level_lightmaps(scene);
  const auto sphere_gpu = renderer.upload(with_sphere, &room_loaded.set, render::LightmapFormat::half_float);
  render::FrameDescription sf = room_frame(scene, *sphere_gpu, &room_loaded.set);
  const std::size_t sphere_part = sf.opaque.size();
  {
    render::SceneAsset one = with_sphere;
    one.instances = {with_sphere.instances.back()};
    sphere_gpu->append_draws(one, glm::mat4(1.0f), sf.opaque);
  }
  const bake::GroundTruth sphere_truth = truth(jobs, traced_sphere, sf, truth_paths);
  const render::HostImage sphere_reference = sphere_truth.display_image();
  // The sphere's pixels: where the frame drawn with only the sphere lit differs from without.
  render::FrameDescription mask_frame = sf;
  mask_frame.opaque.resize(sphere_part);
  renderer.render(mask_frame, *sphere_gpu);
  const render::HostImage without = renderer.read_output();
  for (float spacing : {0.25f, 0.5f, 1.0f}) {
    std::vector<glm::vec3> positions;
    for (float x = -0.9f; x <= 0.91f; x += spacing)
      for (float y = 0.15f; y <= 1.91f; y += spacing)
        for (float z = -0.9f; z <= 0.91f; z += spacing) positions.emplace_back(x, y, z);
    bake::ProbeBakeSettings ps = bake::level_probe_settings();
    ps.samples = 1024;
    const bake::ProbeBake probes = bake::bake_probes(jobs, traced, lb.lights, positions, ps);
    std::vector<render::ProbeSite> sites;
    for (const glm::vec3& p : positions) sites.push_back({glm::dvec3(p), 2.0f * spacing});
    render::ProbeIndex index;
    index.build(sites);
    render::ProbeHit hits[render::kIblProbes + 1];
    const uint32_t n = index.nearest(glm::dvec3(kSphereAt), render::kIblProbes + 1, hits);
    const render::ProbeBlend blend = render::blend_probes(std::span(hits, n), index);
    render::Sh9 world = render::sh_constant(scene.ambient);
    world *= blend.ambient;
    for (uint32_t i = 0; i < blend.count; ++i) {
      render::Sh9 s = probes.probes[blend.probe[i]];
      s *= blend.weight[i];
      world += s;
    }
    const render::Sh9 view_sh = render::sh_rotate(world, glm::mat3(sf.view.view));
    render::FrameDescription f = sf;
    f.ibl_sh = {view_sh};
    f.ibl_maps = {render::encode_ibl_map(view_sh)};
    f.opaque[sphere_part].ibl = 0;
    for (bool map : {true, false}) {
      renderer.settings().ibl_map = map;
      renderer.render(f, *sphere_gpu);
      const render::HostImage img = renderer.read_output();
      const render::FlipResult e = render::flip(sphere_reference, img);
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t i = 0; i < e.map.size(); ++i)
        if (std::memcmp(&img.pixels[4 * i], &without.pixels[4 * i], 3) != 0) sum += e.map[i], ++count;
      const double mean = count ? sum / double(count) : 0.0;
      std::printf("probes %.2f m apart (%zu) %-4s sphere FLIP %.4f over %zu pixels\n", spacing, positions.size(),
                  map ? "map" : "sh", mean, count);
      result["probes"].push_back({{"spacing", spacing}, {"probes", positions.size()}, {"ibl", map ? "map" : "sh"},
                                  {"sphere_flip_mean", mean}, {"sphere_pixels", count}});
    }
  }
  renderer.settings().ibl_map = true;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(fs::path(out).parent_path());
  std::ofstream(out) << result.dump(2) << "\n";
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
