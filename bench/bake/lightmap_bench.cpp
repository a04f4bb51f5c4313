// lightmap_bench: bake time against error for the lightmap baker (docs/BAKING.md "Bake time
// against error (lightmaps)"). On a level's lightmapped parts (every k-th of them, at most
// --parts, at --texels-per-metre), bakes at each indirect sample count of --samples and once at
// --converged samples, the same layout every time; the error of a bake is the RMS over the
// covered texels of |luminance(bake) - luminance(converged)|, relative to the converged bake's
// mean luminance (the RGB light: direct light is exact, so the error is the indirect paths'
// noise; the converged bake's own noise is in it too). Each bake runs --repeats times (median
// time) with the default worker count, the smallest and largest sample counts also with 1
// worker (the 1 against 2 figure).
//
// Run: build/bench/bake/lightmap_bench [--level assets/levels/industrial.json] [--parts 48]
//        [--samples 4,16,64,256] [--converged 2048] [--bounces 2] [--texels-per-metre 2]
//        [--repeats 3] [--out bench/bake/results/lightmap_bench.json]
// Plot: python3 bench/bake/plot_lightmap_bench.py bench/bake/results/lightmap_bench.json docs/images
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

using namespace halogen;

double luminance(const glm::vec4& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

double bake_error(const bake::Lightmap& test, const bake::Lightmap& converged) {
  const uint32_t size = converged.layout.page_size;
  double sq = 0.0, mean = 0.0;
  std::size_t n = 0;
  for (uint32_t page = 0; page < converged.layout.pages; ++page)
    for (uint32_t y = 0; y < size; ++y)
      for (uint32_t x = 0; x < size; ++x) {
        if (!converged.covered[(std::size_t(page) * size + y) * size + x]) continue;
        const double want = luminance(converged.texel(page, x, y)), got = luminance(test.texel(page, x, y));
        sq += (got - want) * (got - want);
        mean += want;
        n += 1;
      }
  if (n == 0) return 0.0;
  mean /= double(n);
  return std::sqrt(sq / double(n)) / std::max(mean, 1e-9);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lightmap_bench: lightmap bake time against error"};
  std::string level = HALOGEN_DEFAULT_LEVEL, samples_arg = "4,16,64,256", out = "lightmap_bench.json";
  uint32_t parts = 48, converged_samples = 2048, bounces = 2;
  float texels_per_metre = 2.0f;
  int repeats = 3;
  app.add_option("--level", level, "level or scene file");
  app.add_option("--parts", parts, "at most this many lightmapped parts (every k-th)")->check(CLI::Range(1u, 1000000u));
  app.add_option("--samples", samples_arg, "indirect paths per texel, comma-separated");
  app.add_option("--converged", converged_samples, "paths per texel of the converged bake")->check(CLI::Range(1u, 1u << 20));
  app.add_option("--bounces", bounces, "bounces")->check(CLI::Range(0u, 16u));
  app.add_option("--texels-per-metre", texels_per_metre, "lightmap density")->check(CLI::Range(0.25f, 64.0f));
  app.add_option("--repeats", repeats, "bakes per setting (median time)")->check(CLI::Range(1, 50));
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<uint32_t> counts;
    std::stringstream ss(samples_arg);
    for (std::string item; std::getline(ss, item, ',');) counts.push_back(uint32_t(std::stoul(item)));
    const bake::LevelBake lb = bake::prepare_level_bake(level, bake::ProbeBakeSettings{});
    const bake::TraceScene scene(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
    bake::LightmapSettings settings;
    settings.bounces = bounces;
    settings.texels_per_metre = texels_per_metre;
    const std::size_t step = std::max<std::size_t>(1, (lb.lightmap_parts.size() + parts - 1) / parts);
    for (std::size_t i = 0; i < lb.lightmap_parts.size(); i += step) settings.parts.push_back(lb.lightmap_parts[i]);
    const bake::LightmapLayout layout = bake::layout_lightmap(scene, settings);
    std::printf("%s: %zu of %zu lightmapped parts, %zu charts on %u pages of %u at %.1f texels per metre, %u bounces\n",
                level.c_str(), settings.parts.size(), lb.lightmap_parts.size(), layout.charts.size(), layout.pages,
                layout.page_size, double(texels_per_metre), bounces);
    nlohmann::json rows = nlohmann::json::array();
    auto run = [&](uint32_t samples, uint32_t threads, int times, bake::Lightmap& last) {
      jobs::SchedulerConfig config;
      config.threads = threads;
      jobs::JobScheduler jobs(config);
      bake::LightmapSettings s = settings;
      s.samples = samples;
      std::vector<double> seconds;
      for (int i = 0; i < times; ++i) {
        last = bake::bake_lightmap(jobs, scene, lb.lights, s);
        seconds.push_back(last.seconds);
      }
      return std::pair{median(seconds), jobs.worker_count()};
    };
    bake::Lightmap converged;
    const auto [converged_s, converged_workers] = run(converged_samples, 0, 1, converged);
    std::size_t texels = 0;
    for (uint8_t c : converged.covered) texels += c;
    std::printf("converged: %u paths per texel, %zu texels, %.2f s (%u workers), %.1f Mrays\n", converged_samples, texels,
                converged_s, converged_workers, double(converged.rays) * 1e-6);
    rows.push_back({{"converged", true}, {"samples", converged_samples}, {"seconds", converged_s}, {"workers", converged_workers},
                    {"rays", converged.rays}, {"texels", texels}, {"parts", settings.parts.size()}});
    std::printf("%8s %8s %10s %10s %10s\n", "samples", "workers", "seconds", "Mrays/s", "error");
    for (uint32_t samples : counts) {
      std::vector<uint32_t> worker_counts = {0};
      if (samples == counts.front() || samples == counts.back()) worker_counts.push_back(1);
      for (uint32_t threads : worker_counts) {
        bake::Lightmap b;
        const auto [seconds, workers] = run(samples, threads, repeats, b);
        const double error = bake_error(b, converged);
        std::printf("%8u %8u %10.3f %10.2f %10.4f\n", samples, workers, seconds, double(b.rays) * 1e-6 / seconds, error);
        rows.push_back({{"samples", samples}, {"workers", workers}, {"seconds", seconds}, {"rays", b.rays}, {"error", error},
                        {"texels", texels}, {"parts", settings.parts.size()}});
      }
    }
    std::ofstream(out) << rows.dump(1) << "\n";
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lightmap_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
