// error_bench: run time against image error for each of the renderer's optimisation knobs
// (issue 9, docs/BENCHMARKS.md "Run time against image error"). For every scene and size:
//   - the reference image (RendererDesc::precision = reference: nothing packed, nothing skipped);
//   - the default settings;
//   - each knob swept alone away from the default.
// Each row holds the median GPU time (the sum of the passes' timestamps) and wall time over the
// timed frames, and the image's error against the reference: mean and 99th-percentile FLIP,
// PSNR and the max 8-bit difference. Beside it, the same figures against the ground truth
// (bake/ground_truth.h: the CPU ray tracer, the same light model with exact visibility for the
// lights the frame shadows, direct light only): errors the reference mode shares with the
// default (shadow maps, PCF, cascades, biases) show only there. Decals and the weapon are not
// traced, so the ground-truth figures compare the setting's frame rendered again without them. It also holds the frame's physical floor, measured in the
// same run: the G-buffer clear, plus the constant fill per covered pixel, plus one full-screen
// light's shading per shaded pixel, plus the geometry pass's cost per triangle. frame / floor
// says how far the frame is from what its pixels and triangles must cost.
//
// Scenes: the sandbox level at two replay markers (the courtyard fight's burst at the spray
// wall, tick 240; the corridor walk at the hall door, tick 200), FlightHelmet (the smoke
// frame), and a grid of 64 small point lights over a floor.
//
// Post-processing (error_post.cpp): the motion blur against many sub-frames averaged in time, the
// depth of field against a brute-force scatter; --post-only runs only those, --no-post skips them.
//
// Run: build/bench/render/error_bench [--frames 5] [--sizes 1280x720,640x360] [--scenes a,b]
//        [--out bench/render/results/error_bench.json] [--no-ground-truth] [--ground-truth-dir DIR]
//        [--post-only | --no-post] [--subframes 64] [--post-images DIR]
// Plot: python3 bench/render/plot_error.py bench/render/results/error_bench.json docs/images
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "bench_scenes.h"
#include "error_post.h"
#include "halogen/bake/ground_truth.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/cascades.h"
#include "halogen/render/context.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/image_compare.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen {
namespace {

using render::FrameDescription;
using render::HostImage;

using bench::Scene;
using bench::kReferenceLodBias;

constexpr float kDefaultShadowMinSize = gameplay::ExtractionSettings{}.shadow_min_object_size;

// One setting of the sweep: a knob at a value, applied to a copy of the frame and the
// renderer's settings; `scale` < 1 renders smaller and upsamples to the full size; `samples` > 1
// renders multisampled (RendererDesc::samples, skipped where the device lacks the count).
struct Setting {
  std::string knob;
  std::string value;
  std::function<void(FrameDescription&, render::RendererSettings&)> apply;
  float scale = 1.0f;
  uint32_t samples = 1;
};

std::vector<Setting> settings_for(const FrameDescription& f, const Scene& scene) {
  std::vector<Setting> out;
  out.push_back({"default", "talk", [](FrameDescription&, render::RendererSettings&) {}});
  for (const auto& [size, frame] : scene.by_shadow_min_size) {
    if (size == 0.0f || size == kDefaultShadowMinSize) continue;  // 0 is the reference's
    const FrameDescription* other = &frame;
    out.push_back({"shadow_min_object_size", std::to_string(size),
                   [other](FrameDescription& f, render::RendererSettings&) { f = *other; }});
  }
  for (const auto& [bias, frame] : scene.by_lod_bias)
    out.push_back({"lod_bias", bias == kReferenceLodBias ? "finest" : std::to_string(bias),
                   [other = &frame](FrameDescription& f, render::RendererSettings&) { f = *other; }});
  if (scene.by_shadow_min_size.count(0.0f))
    out.push_back({"shadow_min_object_size", "0.000000", [other = &scene.by_shadow_min_size.at(0.0f)](
                                                              FrameDescription& f, render::RendererSettings&) { f = *other; }});
  auto lights = [](auto fn) { return [fn](FrameDescription& f, render::RendererSettings&) { for (auto& l : f.lights) fn(l); }; };
  if (!f.lights.empty()) {
    for (float t : {0.0f, 0.2f, 0.5f, 10.0f})  // default 0.08 rad
      out.push_back({"marking_threshold", std::to_string(t), lights([t](render::LocalLight& l) { l.min_marked_angular_size = t; })});
    bool shadows = std::any_of(f.lights.begin(), f.lights.end(), [](const render::LocalLight& l) { return l.cast_shadows; });
    if (shadows)
      for (uint32_t taps : {1u, 4u, 16u})  // default 9 (3x3)
        out.push_back({"shadow_filter_taps", std::to_string(taps),
                       [taps](FrameDescription&, render::RendererSettings& s) { s.shadow_filter_taps = taps; }});
    if (shadows)
      for (uint32_t size : {512u, 2048u})  // default 1024
        out.push_back({"shadow_map_size", std::to_string(size),
                       [size](FrameDescription&, render::RendererSettings& s) { s.shadow_map_size = size; }});
    if (shadows)
      for (float off : {0.0f, 0.3f, 0.6f})  // default 0.15 (fade from 0.35)
        out.push_back({"shadow_off_size", std::to_string(off), lights([off](render::LocalLight& l) {
                         l.shadow_off_size = off;
                         l.shadow_fade_start = off > 0.0f ? off * 2.33f : 0.0f;
                       })});
    if (shadows) {  // the shadow maps' biases (defaults: constant 2, slope 2.5, normal offset 1.5 texels)
      for (float b : {0.0f, 1.0f, 4.0f})
        out.push_back({"shadow_bias_constant", std::to_string(b),
                       [b](FrameDescription&, render::RendererSettings& s) { s.shadow_bias_constant = b; }});
      for (float b : {0.0f, 5.0f})
        out.push_back({"shadow_bias_slope", std::to_string(b),
                       [b](FrameDescription&, render::RendererSettings& s) { s.shadow_bias_slope = b; }});
    }
    if (shadows || f.sun_shadow.count > 0)
      for (float n : {0.0f, 0.75f, 3.0f})
        out.push_back({"shadow_normal_offset_texels", std::to_string(n),
                       [n](FrameDescription&, render::RendererSettings& s) { s.shadow_normal_offset_texels = n; }});
    for (auto m : {render::LightingMethod::stencil_volumes, render::LightingMethod::full_screen,
                   render::LightingMethod::tiled, render::LightingMethod::forward_single_pass,
                   render::LightingMethod::forward_multi_pass, render::LightingMethod::adaptive})
      if (m != render::RendererSettings{}.lighting)  // the default is the row every knob starts from
        out.push_back({"lighting", render::lighting_method_name(m),
                       [m](FrameDescription&, render::RendererSettings& s) { s.lighting = m; }});
    out.push_back({"conditional_rendering", "off",
                   [](FrameDescription&, render::RendererSettings& s) { s.conditional_rendering = false; }});
  }
  if (!f.suns.empty()) {
    out.push_back({"sun_stencil", "off", [](FrameDescription&, render::RendererSettings& s) { s.sun_stencil = false; }});
    // The sun's cascades again with other settings, over the same casters.
    auto recascade = [](auto change) {
      return [change](FrameDescription& frame, render::RendererSettings&) {
        render::DirectionalLight sun = frame.suns[frame.sun_shadow.sun];
        change(sun.cascades);
        std::vector<render::DrawPart> casters;
        for (uint32_t c = 0; c < frame.sun_shadow.count; ++c)
          for (const render::DrawPart& p : frame.sun_shadow.parts[c])
            if (std::none_of(casters.begin(), casters.end(), [&](const render::DrawPart& q) {
                  return q.primitive == p.primitive && q.world == p.world;
                }))
              casters.push_back(p);
        const uint32_t index = frame.sun_shadow.sun;
        frame.suns[index] = sun;
        frame.sun_shadow = render::compute_sun_shadow(frame.view, sun, index, frame.origin);
        for (uint32_t c = 0; c < frame.sun_shadow.count; ++c) frame.sun_shadow.parts[c] = casters;
      };
    };
    if (f.sun_shadow.count > 0) {
      for (uint32_t n : {1u, 2u, 3u})  // default 4
        out.push_back({"cascades", std::to_string(n), recascade([n](render::CascadeSettings& c) { c.count = n; })});
      for (float lambda : {0.3f, 0.5f, 0.95f})  // default 0.75: between linear (0) and logarithmic (1) splits
        out.push_back({"cascade_split_lambda", std::to_string(lambda),
                       recascade([lambda](render::CascadeSettings& c) { c.split_lambda = lambda; })});
      // Default 60 m. Only shorter: the frame's casters were culled for the default's volume.
      for (float distance : {30.0f})
        out.push_back({"cascade_shadow_distance", std::to_string(distance),
                       recascade([distance](render::CascadeSettings& c) { c.shadow_distance = distance; })});
    }
  }
  // The sun's shadow on transparents (issue 22; the talk's forward pass has none).
  if (!f.transparent.empty() && f.sun_shadow.count > 0)
    out.push_back({"transparent_sun_shadow", "on",
                   [](FrameDescription&, render::RendererSettings& s) { s.transparent_sun_shadow = true; }});
  // The talk's low-resolution particles (issue 22): time and error against full size (1).
  if (!f.particles.empty())
    for (uint32_t r : {2u, 4u})
      out.push_back({"particle_resolution", std::to_string(r),
                     [r](FrameDescription&, render::RendererSettings& s) { s.particle_resolution = r; }});
  for (float scale : {0.75f, 0.5f})
    out.push_back({"resolution_scale", std::to_string(scale), [](FrameDescription&, render::RendererSettings&) {}, scale});
  // MSAA (issue 24): the G-buffer at 4 samples, lit once per pixel but per sample on edges; and
  // with looser and stricter edges.
  out.push_back({"msaa_samples", "4", [](FrameDescription&, render::RendererSettings&) {}, 1.0f, 4});
  out.push_back({"msaa_edge_normal", "0.5", [](FrameDescription&, render::RendererSettings& rs) { rs.msaa_edge_normal = 0.5f; },
                 1.0f, 4});
  out.push_back({"msaa_edge_depth", "0.002", [](FrameDescription&, render::RendererSettings& rs) { rs.msaa_edge_depth = 0.002f; },
                 1.0f, 4});
  // The talk's scheme (each pixel once, looping over its samples) and every sample on its own,
  // against the edges' default; each sample taking the whole shadow kernel.
  for (render::MsaaLighting m : {render::MsaaLighting::talk, render::MsaaLighting::every_sample})
    out.push_back({"msaa_lighting", render::msaa_lighting_name(m),
                   [m](FrameDescription&, render::RendererSettings& rs) { rs.msaa_lighting = m; }, 1.0f, 4});
  out.push_back({"msaa_shadow_taps", "full",
                 [](FrameDescription&, render::RendererSettings& rs) { rs.msaa_shadow_taps_alternate = false; }, 1.0f, 4});
  out.push_back({"msaa_resolve", "before_tone_map",
                 [](FrameDescription&, render::RendererSettings& rs) { rs.msaa_resolve_after_tone_map = false; }, 1.0f, 4});
  return out;
}

using bench::median;
using bench::pass_ms;
using bench::time_frames;
using bench::Timed;

std::size_t covered_pixels(render::DeferredRenderer& r) {
  std::size_t n = 0;
  for (float d : r.read_depth()) n += d < 1.0f ? 1 : 0;
  return n;
}

// The physical floor at one size: the G-buffer clear (an empty frame), the constant fill of a
// screen-filling plane, and one full-screen light over it; per-pixel costs from their difference.
// Plus the triangle term: a dense sphere far away (a quarter of a million triangles over a few
// hundred pixels) gives the geometry pass's cost per triangle drawn beyond its pixels' fill.
// The frame's floor counts its geometry pass's triangles (FrameStats::triangles); its shadow
// passes redraw triangles too and are left out, so the floor stays below what the frame must cost.
struct Floor {
  double clear_ms = 0.0, fill_ms_per_px = 0.0, shade_ms_per_px = 0.0, ms_per_triangle = 0.0;
  double of(std::size_t covered, uint64_t shaded, uint64_t triangles) const {
    return clear_ms + fill_ms_per_px * double(covered) + shade_ms_per_px * double(shaded) +
           ms_per_triangle * double(triangles);
  }
};

Floor measure_floor(const render::Context& ctx, render::PipelineCache& cache, uint32_t w, uint32_t h, int frames) {
  render::DeferredRenderer r(ctx, cache, {w, h});
  render::SceneAsset asset;
  render::MaterialAsset m;
  m.base_color = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  render::add_plane(asset, 400.0f, glm::mat4(1.0f), render::add_material(asset, m));
  const auto scene = r.upload(asset);
  FrameDescription empty;
  empty.view = render::make_view(glm::inverse(glm::lookAt(glm::vec3(0, 2, 0), glm::vec3(0, 0, -0.001f), glm::vec3(0, 0, -1))), 1.0f,
                                 float(w) / float(h), 0.1f, 100.0f);
  FrameDescription filled = empty;
  scene->append_draws(asset, glm::mat4(1.0f), filled.opaque);
  // The dense sphere: 256 rings of 512 segments, 0.5 m across at 40 m, in its own scene.
  render::SceneAsset dense_asset;
  render::add_sphere(dense_asset, 0.25f, 256, 512, glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -38.0f, 0.0f)),
                     render::add_material(dense_asset, m));
  const auto dense_scene = r.upload(dense_asset);
  FrameDescription dense = empty;
  dense_scene->append_draws(dense_asset, glm::mat4(1.0f), dense.opaque);
  FrameDescription lit = filled;
  render::LocalLight l;
  l.position = {0.0f, 1.0f, 0.0f};
  l.radius = 50.0f;
  lit.lights.push_back(l);
  r.settings().lighting = render::LightingMethod::full_screen;  // one full-screen light: every pixel shaded once
  Floor f;
  std::vector<double> clear, fill, shade, sphere;
  uint64_t sphere_triangles = 0;
  std::size_t sphere_pixels = 0;
  for (int i = 0; i < frames + 1; ++i) {
    const render::FrameStats e = r.render(empty, *scene), g = r.render(filled, *scene), s = r.render(lit, *scene);
    const render::FrameStats d = r.render(dense, *dense_scene);
    if (i == 0) {
      sphere_triangles = d.triangles;
      sphere_pixels = covered_pixels(r);
      continue;
    }
    clear.push_back(pass_ms(e, "geometry"));
    fill.push_back(pass_ms(g, "geometry"));
    shade.push_back(pass_ms(s, "lighting"));
    sphere.push_back(pass_ms(d, "geometry"));
  }
  const double px = double(w) * double(h);
  f.clear_ms = median(clear);
  f.fill_ms_per_px = std::max(median(fill) - f.clear_ms, 0.0) / px;
  f.shade_ms_per_px = median(shade) / px;
  f.ms_per_triangle = std::max(median(sphere) - f.clear_ms - f.fill_ms_per_px * double(sphere_pixels), 0.0) /
                      double(std::max<uint64_t>(sphere_triangles, 1));
  return f;
}

// The frame as the ground truth sees it: no decals, no weapon view-model (neither is traced).
bool has_untraced(const FrameDescription& f) { return !f.decals.empty() || !f.weapon.empty(); }
FrameDescription without_untraced(FrameDescription f) {
  f.decals.clear();
  f.weapon.clear();
  return f;
}

// What the ground-truth figures compare: the image itself, or for a frame with decals or the
// weapon, the same frame rendered once more without them.
HostImage traced_comparable(render::DeferredRenderer& r, const FrameDescription& f, const render::GpuScene& scene,
                            const HostImage& image) {
  if (!has_untraced(f)) return image;
  r.render(without_untraced(f), scene);
  return r.read_output();
}

bake::GroundTruth ground_truth(jobs::JobScheduler& jobs, const std::string& name, const render::SceneAsset& asset,
                               const FrameDescription& frame, uint32_t w, uint32_t h) {
  const FrameDescription f = without_untraced(frame);
  const bake::TraceScene scene = bake::TraceScene::of_frame(asset, f);
  bake::GroundTruthSettings gs;
  gs.width = w;
  gs.height = h;
  gs.visibility = bake::Visibility::casting_lights;
  bake::ProgressBar bar("ground truth " + name, bake::tile_count(w, h, gs.tile_size), bake::ProgressBar::stderr_is_terminal());
  bake::RunControl control;
  control.progress = &bar;
  return bake::render_ground_truth(jobs, scene, f, gs, control);
}

}  // namespace
}  // namespace halogen

int main(int argc, char** argv) {
  using namespace halogen;
  CLI::App app{"error_bench: run time against image error per optimisation knob, against the reference mode"};
  int frames = 5;
  std::string sizes_arg = "1280x720,640x360", scenes_arg, out = "error_bench.json";
  app.add_option("--frames", frames, "timed frames per setting (median)")->check(CLI::Range(1, 100));
  app.add_option("--sizes", sizes_arg, "WxH,WxH,...");
  app.add_option("--scenes", scenes_arg, "only these scenes (sandbox_courtyard, sandbox_hall, flighthelmet, light_grid_64, lod_field)");
  app.add_option("--out", out, "JSON output");
  bool no_ground_truth = false;
  std::string ground_truth_dir;
  app.add_flag("--no-ground-truth", no_ground_truth, "skip the ray-traced ground truth and its columns");
  app.add_option("--ground-truth-dir", ground_truth_dir,
                 "write each ground truth there as <scene>_<W>x<H>.exr/.png, with the default's and the reference's "
                 "frames and FLIP maps against it");
  bool no_ss = false;
  app.add_flag("--no-ss", no_ss,
               "skip the supersampled frame (2W x 2H at one sample, box-filtered) and the ss_ columns against it "
               "(the default, the reference and the MSAA rows)");
  std::string knobs_arg;
  app.add_option("--knobs", knobs_arg, "only the knobs named (comma-separated; the default and the reference always run)");
  bool post_only = false, no_post = false;
  bench::PostKnobOptions post;
  app.add_flag("--post-only", post_only, "only the post-processing knobs (motion blur, depth of field)");
  app.add_flag("--no-post", no_post, "skip the post-processing knobs");
  app.add_option("--subframes", post.subframes, "the motion blur reference's sub-frames")->check(CLI::Range(2, 1024));
  app.add_option("--post-images", post.image_dir, "write the post knobs' reference, default and off images here");
  CLI11_PARSE(app, argc, argv);
  post.frames = frames;
  try {
    const auto sizes = bench::parse_sizes(sizes_arg, true);
    render::Context ctx(render::ContextDesc{});
    render::PipelineCache cache(ctx, render::PipelineCache::default_folder());
    std::vector<Scene> scenes;
    auto wanted = [&](const std::string& name) {
      return !post_only && (scenes_arg.empty() || scenes_arg.find(name) != std::string::npos);
    };
    if (wanted("sandbox_courtyard")) scenes.push_back(bench::sandbox_scene("sandbox_courtyard", "courtyard_fight.hreplay", 240));
    if (wanted("sandbox_hall")) scenes.push_back(bench::sandbox_scene("sandbox_hall", "corridor_walk.hreplay", 200));
    if (wanted("flighthelmet")) scenes.push_back(bench::helmet_scene());
    if (wanted("light_grid_64")) scenes.push_back(bench::light_grid_scene());
    if (wanted("lod_field")) scenes.push_back(bench::lod_field_scene());

    nlohmann::json rows = nlohmann::json::array();
    jobs::JobScheduler trace_jobs(jobs::SchedulerConfig{});
    if (!post_only)
      std::printf("%-18s %-9s %-27s %-9s %8s %8s %8s %7s %6s %4s %7s %8s %6s %4s\n", "scene", "size", "knob", "value", "gpu ms",
                "wall ms", "FLIP", "p99", "PSNR", "max", "x floor", "GT FLIP", "PSNR", "max");
    for (const auto& [w, h] : sizes) {
      if (!no_post) bench::run_post_knobs(ctx, cache, w, h, post, rows);
      if (post_only) continue;
      const Floor floor = measure_floor(ctx, cache, w, h, frames);
      std::printf("floor %ux%u: clear %.2f ms, fill %.2f ns/px, one full-screen light %.2f ns/px, %.2f ns a triangle\n", w, h,
                  floor.clear_ms, floor.fill_ms_per_px * 1e6, floor.shade_ms_per_px * 1e6, floor.ms_per_triangle * 1e6);
      {  // an empty frame against the clear-only floor ("a pass with nothing to do costs nothing")
        render::DeferredRenderer r(ctx, cache, {w, h});
        const render::SceneAsset none;
        const auto empty_scene = r.upload(none);
        FrameDescription empty;
        empty.view = render::make_view(glm::mat4(1.0f), 1.0f, float(w) / float(h), 0.1f, 10.0f);
        const Timed t = time_frames(r, empty, *empty_scene, frames);
        std::printf("empty frame %ux%u: %.2f ms GPU (geometry clear %.2f + output %.2f), clear-only floor %.2f ms: ratio %.2f\n",
                    w, h, t.gpu, pass_ms(t.last, "geometry"), pass_ms(t.last, "output"), floor.clear_ms, t.gpu / floor.clear_ms);
        rows.push_back({{"empty_frame", true}, {"width", w}, {"height", h}, {"gpu_ms", t.gpu}, {"clear_ms", floor.clear_ms},
                        {"ratio", t.gpu / floor.clear_ms}});
      }
      rows.push_back({{"floor", true}, {"width", w}, {"height", h}, {"clear_ms", floor.clear_ms},
                      {"fill_ns_per_px", floor.fill_ms_per_px * 1e6}, {"shade_ns_per_px", floor.shade_ms_per_px * 1e6},
                      {"triangle_ns", floor.ms_per_triangle * 1e6}});
      for (Scene& s : scenes) {
        render::RendererDesc ref_desc{w, h};
        ref_desc.precision = render::GBufferPrecision::reference;
        render::DeferredRenderer reference(ctx, cache, ref_desc), talk(ctx, cache, {w, h});
        const auto ref_scene = reference.upload(s.asset, &s.lightmaps);
        const auto talk_scene = talk.upload(s.asset, &s.lightmaps);
        if (!s.decals.kinds.empty()) {
          reference.set_decals(s.decals);
          talk.set_decals(s.decals);
        }
        FrameDescription base = s.frame;
        if (s.complete) s.complete(s, *talk_scene, base);
        // The reference skips nothing: for the sandbox frames, extracted without small-object
        // skipping in shadow maps.
        const FrameDescription& ref_frame = s.by_shadow_min_size.count(0.0f)   ? s.by_shadow_min_size.at(0.0f)
                                            : s.by_lod_bias.count(kReferenceLodBias) ? s.by_lod_bias.at(kReferenceLodBias)
                                                                                     : base;
        const Timed ref_t = time_frames(reference, ref_frame, *ref_scene, frames);
        const HostImage ref_image = reference.read_output();
        // The ground truth of the reference's frame (nothing skipped, the finest LOD).
        HostImage gt_image;
        if (!no_ground_truth) {
          const bake::GroundTruth gt = ground_truth(trace_jobs, s.name, s.asset, ref_frame, w, h);
          gt_image = gt.display_image();
          std::printf("ground truth %s %ux%u: %.2f s, %.2f Mrays\n", s.name.c_str(), w, h, gt.seconds, double(gt.rays) * 1e-6);
          rows.push_back({{"ground_truth", true}, {"scene", s.name}, {"width", w}, {"height", h}, {"seconds", gt.seconds},
                          {"rays", gt.rays}, {"workers", trace_jobs.worker_count()}});
          if (!ground_truth_dir.empty())
            bake::write_ground_truth(gt, ground_truth_dir + "/" + s.name + "_" + std::to_string(w) + "x" + std::to_string(h));
        }
        // Aliasing's measure (issue 24): the same frame at four times the pixels, one sample
        // each, averaged 2x2 in linear light; the talk's precision and the default settings.
        HostImage ss_image;
        if (!no_ss) {
          render::DeferredRenderer ss(ctx, cache, {2 * w, 2 * h});
          const auto ss_scene = ss.upload(s.asset, &s.lightmaps);
          if (!s.decals.kinds.empty()) ss.set_decals(s.decals);
          ss.render(base, *ss_scene);
          ss_image = render::downsample_box(ss.read_output(), 2);
        }
        auto emit = [&](const std::string& knob, const std::string& value, const Timed& t, const HostImage& image,
                        const HostImage& comparable, std::size_t covered) {
          const render::FlipResult fr = render::flip(ref_image, image);
          const double p = render::psnr(ref_image, image);
          const int md = render::max_channel_difference(ref_image, image);
          // Pixels lit by a light: the volumes' (queried), the sun's marked ones, and the tiled
          // pass's light evaluations (each a light at a pixel, priced as one full-screen light's).
          const uint64_t shaded = t.last.pixels_shaded + t.last.sun_marked_pixels + t.last.tiled_pixel_lights;
          const double floor_ms = floor.of(covered, shaded, t.last.triangles);
          nlohmann::json row = {{"scene", s.name}, {"width", w}, {"height", h}, {"knob", knob}, {"value", value}, {"gpu_ms", t.gpu},
                                {"wall_ms", t.wall}, {"flip_mean", fr.mean}, {"flip_p99", fr.p99}, {"psnr", std::isinf(p) ? 999.0 : p},
                                {"max_diff", md}, {"floor_ms", floor_ms}, {"frame_over_floor", t.gpu / floor_ms},
                                {"pixels_shaded", shaded}, {"covered_pixels", covered}, {"triangles", t.last.triangles}, {"draws", t.last.draws},
                                {"shadow_maps", t.last.shadow_maps}, {"cascades", t.last.cascades}};
          std::printf("%-18s %4ux%-4u %-27s %-9s %8.2f %8.2f %8.5f %7.4f %6.2f %4d %7.2f", s.name.c_str(), w, h, knob.c_str(),
                      value.c_str(), t.gpu, t.wall, fr.mean, fr.p99, std::isinf(p) ? 999.0 : p, md, t.gpu / floor_ms);
          if (!ss_image.empty() && (knob == "default" || knob == "reference" || knob.rfind("msaa_", 0) == 0)) {
            const render::FlipResult sf = render::flip(ss_image, image);
            std::printf(" SS %8.5f", sf.mean);
            row["ss_flip_mean"] = sf.mean;
            row["ss_flip_p99"] = sf.p99;
          }
          if (!gt_image.empty()) {
            const render::FlipResult gf = render::flip(gt_image, comparable);
            const double gp = render::psnr(gt_image, comparable);
            const int gm = render::max_channel_difference(gt_image, comparable);
            std::printf(" %8.5f %6.2f %4d", gf.mean, std::isinf(gp) ? 999.0 : gp, gm);
            row["gt_flip_mean"] = gf.mean;
            row["gt_flip_p99"] = gf.p99;
            row["gt_psnr"] = std::isinf(gp) ? 999.0 : gp;
            row["gt_max_diff"] = gm;
            if (!ground_truth_dir.empty() && (knob == "default" || knob == "reference")) {  // for a person to compare
              const std::string stem = ground_truth_dir + "/" + s.name + "_" + std::to_string(w) + "x" + std::to_string(h) + "_" + knob;
              render::write_image(comparable, stem + ".png");
              render::write_image(render::flip_heat_map(gf), stem + "_flip.png");
            }
          }
          std::printf("\n");
          std::fflush(stdout);
          rows.push_back(row);
        };
        auto comparable = [&](render::DeferredRenderer& r, const FrameDescription& f, const render::GpuScene& scene,
                              const HostImage& image) { return gt_image.empty() ? image : traced_comparable(r, f, scene, image); };
        {
          // The reference's covered pixels come from its reversed depth: background is 0 there.
          std::size_t covered = 0;
          for (float d : reference.read_depth()) covered += d > 0.0f ? 1 : 0;
          emit("reference", "reference", ref_t, ref_image, comparable(reference, ref_frame, *ref_scene, ref_image), covered);
        }
        for (const Setting& setting : settings_for(base, s)) {
          if (!knobs_arg.empty() && setting.knob != "default" &&
              ("," + knobs_arg + ",").find("," + setting.knob + ",") == std::string::npos)
            continue;
          FrameDescription f = base;
          render::RendererSettings rs;
          setting.apply(f, rs);
          if (setting.samples > 1) {
            if (!(ctx.info().sample_counts & setting.samples)) continue;  // not on this device
            render::RendererDesc md{w, h};
            md.samples = setting.samples;
            render::DeferredRenderer msaa(ctx, cache, md);
            msaa.settings() = rs;
            const auto msaa_scene = msaa.upload(s.asset, &s.lightmaps);
            if (!s.decals.kinds.empty()) msaa.set_decals(s.decals);
            const Timed t = time_frames(msaa, f, *msaa_scene, frames);
            const HostImage image = msaa.read_output();
            emit(setting.knob, setting.value, t, image, comparable(msaa, f, *msaa_scene, image), covered_pixels(msaa));
            continue;
          }
          if (setting.scale < 1.0f) {
            const uint32_t sw = std::max(16u, uint32_t(float(w) * setting.scale)), sh = std::max(16u, uint32_t(float(h) * setting.scale));
            render::DeferredRenderer small(ctx, cache, {sw, sh});
            const auto small_scene = small.upload(s.asset, &s.lightmaps);
            if (!s.decals.kinds.empty()) small.set_decals(s.decals);
            const Timed t = time_frames(small, f, *small_scene, frames);
            const std::size_t covered = std::size_t(double(covered_pixels(small)) / (setting.scale * setting.scale));
            const HostImage image = render::resize_image(small.read_output(), w, h);
            emit(setting.knob, setting.value, t, image,
                 has_untraced(f) && !gt_image.empty() ? render::resize_image(traced_comparable(small, f, *small_scene, image), w, h) : image,
                 covered);
            continue;
          }
          talk.settings() = rs;
          const Timed t = time_frames(talk, f, *talk_scene, frames);
          const std::size_t covered = covered_pixels(talk);
          const HostImage image = talk.read_output();
          emit(setting.knob, setting.value, t, image, comparable(talk, f, *talk_scene, image), covered);
        }
      }
    }
    std::ofstream(out) << rows.dump(1) << "\n";
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
