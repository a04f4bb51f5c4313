// light_scaling_bench: the talk's own claim, measured (issue 9; docs/BENCHMARKS.md "Light
// scaling"). The light grid (render::make_light_grid: a tiled floor with pillars under 1, 4,
// 16, 64, 256, 1024 point lights of one fixed radius), rendered with each lighting method:
//   stencil_volumes      the talk's deferred (volumes, stencil marks, queries, conditional rendering)
//   full_screen          deferred with a full-screen pass per light
//   tiled                deferred, lights culled per 16x16 tile, then shaded per pixel (two compute dispatches)
//   forward_single_pass  each object's shader loops over the lights reaching it
//   forward_multi_pass   each object drawn again per light reaching it, additive
// Two granularities of the floor: "fine", 8 x 8 floor meshes, and "coarse", one floor mesh
// (forward lighting culls lights per object, so its cost follows the objects' sizes).
// Each row: the median over the timed frames of the GPU time (the sum of the passes'
// timestamps) and the wall time, and the image's FLIP against the talk's method at the same
// light count (the methods must agree: tests/render/lighting_methods_test asserts it small)
// and against the reference precision's image (RGBA16F accumulation: what the talk's RGBA8
// target loses by rounding after every light shows here).
// All methods of one size and light count run back to back in one process, so their ratios
// are measured side by side.
//
// Run: build/bench/render/light_scaling_bench [--frames 3] [--sizes 1280x720,640x360]
//        [--lights 1,4,16,64,256,1024] [--floors fine,coarse]
//        [--out bench/render/results/light_scaling.json]
// Plot: /usr/bin/python3 bench/render/plot_light_scaling.py bench/render/results/light_scaling.json docs/images
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/image_error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"

int main(int argc, char** argv) {
  using namespace halogen;
  using render::LightingMethod;
  CLI::App app{"light_scaling_bench: frame time against light count for every lighting method"};
  int frames = 3;
  std::string sizes_arg = "1280x720,640x360", out = "light_scaling.json";
  std::vector<uint32_t> counts = {1, 4, 16, 64, 256, 1024};
  std::vector<std::string> floors = {"fine", "coarse"};
  app.add_option("--frames", frames, "timed frames per method and light count (median)")->check(CLI::Range(1, 100));
  app.add_option("--sizes", sizes_arg, "WxH,WxH,...");
  app.add_option("--lights", counts, "light counts, comma-separated (each rounded up to a square grid)")
      ->delimiter(',')
      ->check(CLI::Range(1u, 65536u));
  app.add_option("--floors", floors, "floor granularities: fine (8 x 8 meshes), coarse (one mesh)")
      ->delimiter(',')
      ->check(CLI::IsMember({"fine", "coarse"}));
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto sizes = bench::parse_sizes(sizes_arg, false);
    render::Context ctx(render::ContextDesc{});
    render::PipelineCache cache(ctx, render::PipelineCache::default_folder());
    nlohmann::json rows = nlohmann::json::array();
    std::printf("%-9s %-6s %6s %-20s %10s %10s %9s %8s %9s %8s\n", "size", "floor", "lights", "method", "gpu ms", "wall ms",
                "FLIP", "p99", "FLIP ref", "x talk");
    for (const auto& [w, h] : sizes)
    for (const std::string& floor : floors) {
      render::DeferredRenderer renderer(ctx, cache, {w, h});
      render::RendererDesc ref_desc{w, h};
      ref_desc.precision = render::GBufferPrecision::reference;
      render::DeferredRenderer reference(ctx, cache, ref_desc);
      for (uint32_t n : counts) {
        const render::LightGrid grid = render::make_light_grid(n, float(w) / float(h), floor == "fine" ? 8 : 1);
        const auto scene = renderer.upload(grid.asset);
        const auto ref_scene = reference.upload(grid.asset);
        render::FrameDescription f;
        f.view = grid.view;
        f.ambient = glm::vec3(0.02f);
        f.lights = grid.lights;
        scene->append_draws(grid.asset, glm::mat4(1.0f), f.opaque);
        reference.render(f, *ref_scene);
        const render::HostImage ref_image = reference.read_output();
        render::HostImage talk_image;
        double talk_gpu = 0.0;
        for (int m = 0; m < static_cast<int>(LightingMethod::count); ++m) {
          const auto method = static_cast<LightingMethod>(m);
          renderer.settings().lighting = method;
          const bench::Timed t = bench::time_frames(renderer, f, *scene, frames);  // warm-up: the method's pipelines
          const render::FrameStats& last = t.last;
          const render::HostImage image = renderer.read_output();
          if (method == LightingMethod::stencil_volumes) {
            talk_image = image;
            talk_gpu = t.gpu;
          }
          const render::FlipResult e = render::flip(talk_image, image);
          const render::FlipResult er = render::flip(ref_image, image);
          std::printf("%4ux%-4u %-6s %6zu %-20s %10.2f %10.2f %9.5f %8.5f %9.5f %8.2f\n", w, h, floor.c_str(), f.lights.size(),
                      render::lighting_method_name(method), t.gpu, t.wall, e.mean, e.p99, er.mean,
                      t.gpu / talk_gpu);
          std::fflush(stdout);
          nlohmann::json passes = nlohmann::json::object();
          for (const render::PassStats& p : last.passes)
            if (p.recorded) passes[p.name] = p.gpu_ms;
          rows.push_back({{"width", w}, {"height", h}, {"floor", floor}, {"objects", f.opaque.size()}, {"lights", f.lights.size()},
                          {"method", render::lighting_method_name(method)}, {"gpu_ms", t.gpu}, {"wall_ms", t.wall},
                          {"flip_mean", e.mean}, {"flip_p99", e.p99}, {"flip_vs_reference", er.mean},
                          {"flip_p99_vs_reference", er.p99}, {"max_diff", render::max_channel_difference(talk_image, image)},
                          {"draws", last.draws}, {"forward_light_pairs", last.forward_light_pairs}, {"tiles", last.tiles},
                          {"pixels_shaded", last.pixels_shaded}, {"lights_lit_nothing", last.lights_lit_nothing},
                          {"passes", passes}});
        }
      }
    }
    std::ofstream(out) << rows.dump(1) << "\n";
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "light_scaling_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
