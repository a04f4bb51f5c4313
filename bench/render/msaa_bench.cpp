// msaa_bench: MSAA's cost per pass (issue 24, docs/BENCHMARKS.md "MSAA"). For every scene and
// size the same frame is rendered by a renderer at one sample and one at four (where the
// device has 4x), the four-sample one with each way of lighting the samples
// (RendererSettings::msaa_lighting: edges, the talk's loop, every sample) and with the resolve
// before the tone map. The configurations take turns, round after round (the order reversed
// every other round), so that a noisy machine's drift falls on all of them alike; each row is
// the median over every timed frame of every round: the GPU time (the sum of the passes'
// timestamps), the wall time, and each pass's GPU time. The talk's claim that lighting costs
// the same as without MSAA ("performance equal to non-MSAA case") is the `lighting` pass's
// ratio, 4x against 1x, printed as measured.
//
// Scenes: the sandbox level at two replay markers (the courtyard fight, tick 240; the corridor
// walk, tick 200), FlightHelmet under the sun, 64 small point lights over a floor (bench_scenes.h).
//
// Run: build/bench/render/msaa_bench [--frames 3] [--rounds 3] [--sizes 640x360,1280x720]
//        [--scenes a,b] [--out bench/render/results/msaa_bench.json]
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "bench_scenes.h"
#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"

namespace halogen {
namespace {

struct Config {
  std::string name;
  uint32_t samples;
  render::MsaaLighting lighting = render::MsaaLighting::edges;
  bool after_tone_map = true;
};

// Every frame's figures of one configuration, over all rounds.
struct Samples {
  std::vector<double> gpu, wall, edge_share;
  std::map<std::string, std::vector<double>> passes;
};

// The passes MSAA touches, in frame order, for the printed table (the JSON has every pass).
constexpr const char* kTablePasses[] = {"geometry", "msaa_edges", "gbuffer_resolve", "light_query", "sun_shadow", "lighting", "tiled_lights",
                                        "accumulation_resolve", "post", "output"};

}  // namespace
}  // namespace halogen

int main(int argc, char** argv) {
  using namespace halogen;
  CLI::App app{"msaa_bench: one sample against four, per pass, each way of lighting the samples"};
  int frames = 3, rounds = 3;
  std::string sizes_arg = "640x360", scenes_arg, out = "msaa_bench.json";
  app.add_option("--frames", frames, "timed frames per configuration and round")->check(CLI::Range(1, 100));
  app.add_option("--rounds", rounds, "rounds of every configuration in turn")->check(CLI::Range(1, 100));
  app.add_option("--sizes", sizes_arg, "WxH,WxH,... (16:9)");
  app.add_option("--scenes", scenes_arg, "only these scenes (sandbox_courtyard, sandbox_hall, flighthelmet, light_grid_64)");
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto sizes = bench::parse_sizes(sizes_arg, true);
    render::Context ctx(render::ContextDesc{});
    render::PipelineCache cache(ctx, render::PipelineCache::default_folder());
    auto wanted = [&](const std::string& name) { return scenes_arg.empty() || scenes_arg.find(name) != std::string::npos; };
    std::vector<bench::Scene> scenes;
    if (wanted("sandbox_courtyard")) scenes.push_back(bench::sandbox_scene("sandbox_courtyard", "courtyard_fight.hreplay", 240));
    if (wanted("sandbox_hall")) scenes.push_back(bench::sandbox_scene("sandbox_hall", "corridor_walk.hreplay", 200));
    if (wanted("flighthelmet")) scenes.push_back(bench::helmet_scene());
    if (wanted("light_grid_64")) scenes.push_back(bench::light_grid_scene());

    std::vector<Config> configs = {{"1x", 1}};
    const bool has_4x = (ctx.info().sample_counts & VK_SAMPLE_COUNT_4_BIT) != 0;
    if (has_4x) {
      configs.push_back({"4x edges", 4, render::MsaaLighting::edges});
      if (ctx.info().post_depth_coverage) configs.push_back({"4x talk", 4, render::MsaaLighting::talk});
      configs.push_back({"4x every_sample", 4, render::MsaaLighting::every_sample});
      configs.push_back({"4x edges, resolve before tone map", 4, render::MsaaLighting::edges, false});
    } else {
      std::printf("msaa_bench: device '%s' has no 4x; one sample only\n", ctx.info().name.c_str());
    }

    nlohmann::json rows = nlohmann::json::array();
    for (const auto& [w, h] : sizes) {
      for (bench::Scene& s : scenes) {
        // One renderer per sample count, each with the scene uploaded; the configurations of
        // one count share it (the settings change per frame).
        std::map<uint32_t, std::unique_ptr<render::DeferredRenderer>> renderers;
        std::map<uint32_t, std::shared_ptr<const render::GpuScene>> uploaded;
        for (const Config& c : configs) {
          if (renderers.count(c.samples)) continue;
          render::RendererDesc d{w, h};
          d.samples = c.samples;
          auto r = std::make_unique<render::DeferredRenderer>(ctx, cache, d);
          uploaded[c.samples] = r->upload(s.asset, &s.lightmaps);
          if (!s.decals.kinds.empty()) r->set_decals(s.decals);
          renderers[c.samples] = std::move(r);
        }
        render::FrameDescription f = s.frame;
        if (s.complete) s.complete(s, *uploaded.at(1), f);
        std::vector<Samples> samples(configs.size());
        for (int round = 0; round < rounds; ++round)
          for (std::size_t k = 0; k < configs.size(); ++k) {
            const std::size_t i = round % 2 ? configs.size() - 1 - k : k;
            const Config& c = configs[i];
            render::DeferredRenderer& r = *renderers.at(c.samples);
            r.settings().msaa_lighting = c.lighting;
            r.settings().msaa_resolve_after_tone_map = c.after_tone_map;
            r.render(f, *uploaded.at(c.samples));  // warm-up: this configuration's pipelines
            for (int n = 0; n < frames; ++n) {
              const render::FrameStats st = r.render(f, *uploaded.at(c.samples));
              samples[i].gpu.push_back(bench::gpu_ms(st));
              samples[i].wall.push_back(st.frame_ms);
              samples[i].edge_share.push_back(st.msaa_edge_share);
              for (const render::PassStats& p : st.passes)
                if (p.recorded) samples[i].passes[p.name].push_back(p.gpu_ms);
            }
          }
        const double one_lighting = bench::median(samples[0].passes["lighting"]);
        const double one_gpu = bench::median(samples[0].gpu);
        std::printf("\n%s %ux%u (medians of %d frames; ms)\n%-34s %8s %6s", s.name.c_str(), w, h, frames * rounds, "config",
                    "gpu", "x 1x");
        for (const char* p : kTablePasses) std::printf(" %10.10s", p);
        std::printf(" %6s\n", "edges");
        for (std::size_t i = 0; i < configs.size(); ++i) {
          const Config& c = configs[i];
          const double gpu = bench::median(samples[i].gpu);
          std::printf("%-34s %8.2f %6.2f", c.name.c_str(), gpu, gpu / one_gpu);
          nlohmann::json passes = nlohmann::json::object();
          for (const auto& [name, v] : samples[i].passes) passes[name] = bench::median(v);
          for (const char* p : kTablePasses)
            std::printf(" %10.2f", samples[i].passes.count(p) ? bench::median(samples[i].passes.at(p)) : 0.0);
          const double lighting = samples[i].passes.count("lighting") ? bench::median(samples[i].passes.at("lighting")) : 0.0;
          std::printf(" %5.1f%%\n", 100.0 * bench::median(samples[i].edge_share));
          rows.push_back({{"scene", s.name},
                          {"width", w},
                          {"height", h},
                          {"config", c.name},
                          {"samples", c.samples},
                          {"msaa_lighting", c.samples > 1 ? render::msaa_lighting_name(c.lighting) : ""},
                          {"resolve_after_tone_map", c.samples > 1 && c.after_tone_map},
                          {"frames", samples[i].gpu.size()},
                          {"gpu_ms", gpu},
                          {"wall_ms", bench::median(samples[i].wall)},
                          {"gpu_over_1x", gpu / one_gpu},
                          {"lighting_over_1x", one_lighting > 0.0 ? lighting / one_lighting : 0.0},
                          {"edge_share", bench::median(samples[i].edge_share)},
                          {"passes", passes}});
        }
        for (std::size_t i = 1; i < configs.size(); ++i)
          if (one_lighting > 0.0)
            std::printf("lighting pass, %s against 1x: %.2fx\n", configs[i].name.c_str(),
                        bench::median(samples[i].passes["lighting"]) / one_lighting);
      }
    }
    std::ofstream(out) << nlohmann::json{{"device", ctx.info().name}, {"driver", ctx.info().driver}, {"rows", rows}}.dump(1)
                       << "\n";
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msaa_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
