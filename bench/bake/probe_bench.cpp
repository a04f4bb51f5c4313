// probe_bench: bake time against error for the SH probe baker (docs/BAKING.md "Bake time against
// error"). On a level's automatic probe grid (at most --probes of them), bakes at each sample
// count of --samples and once at --converged samples; the error of a bake is, per probe, the
// RMS over 48 normals of |irradiance(bake) - irradiance(converged)| / mean irradiance(converged),
// averaged over the probes. Each bake runs --repeats times (median time) with the default worker
// count, and the smallest and largest sample counts also with 1 worker (the 1 against 2 figure).
//
// Run: build/bench/bake/probe_bench [--level assets/levels/industrial.json] [--probes 48]
//        [--samples 64,256,1024,4096] [--converged 16384] [--bounces 2] [--repeats 3]
//        [--out bench/bake/results/probe_bench.json]
// Plot: python3 bench/bake/plot_probe_bench.py bench/bake/results/probe_bench.json docs/images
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
#include "halogen/bake/probes.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

using namespace halogen;

std::vector<glm::vec3> fibonacci_normals(uint32_t n) {
  std::vector<glm::vec3> out;
  for (uint32_t i = 0; i < n; ++i) {
    const float z = 1.0f - 2.0f * (float(i) + 0.5f) / float(n), r = std::sqrt(1.0f - z * z), phi = 2.39996323f * float(i);
    out.push_back({r * std::cos(phi), z, r * std::sin(phi)});
  }
  return out;
}

double luminance(const glm::vec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

double bake_error(const std::vector<bake::Sh9>& test, const std::vector<bake::Sh9>& converged) {
  const auto normals = fibonacci_normals(48);
  double sum = 0.0;
  for (std::size_t p = 0; p < test.size(); ++p) {
    double sq = 0.0, mean = 0.0;
    for (const glm::vec3& n : normals) {
      const double want = luminance(bake::sh_cosine_mean(converged[p], n));
      const double got = luminance(bake::sh_cosine_mean(test[p], n));
      sq += (got - want) * (got - want);
      mean += want;
    }
    mean /= double(normals.size());
    sum += std::sqrt(sq / double(normals.size())) / std::max(mean, 1e-6);
  }
  return sum / double(test.size());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"probe_bench: SH probe bake time against error"};
  std::string level = HALOGEN_DEFAULT_LEVEL, samples_arg = "64,256,1024,4096", out = "probe_bench.json";
  uint32_t probes = 48, converged_samples = 16384, bounces = 2;
  int repeats = 3;
  app.add_option("--level", level, "level or scene file");
  app.add_option("--probes", probes, "at most this many grid probes")->check(CLI::Range(1u, 100000u));
  app.add_option("--samples", samples_arg, "sample counts, comma-separated");
  app.add_option("--converged", converged_samples, "samples of the converged bake")->check(CLI::Range(1u, 1u << 22));
  app.add_option("--bounces", bounces, "bounces")->check(CLI::Range(0u, 16u));
  app.add_option("--repeats", repeats, "bakes per setting (median time)")->check(CLI::Range(1, 50));
  app.add_option("--out", out, "JSON output");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<uint32_t> counts;
    std::stringstream ss(samples_arg);
    for (std::string item; std::getline(ss, item, ',');) counts.push_back(uint32_t(std::stoul(item)));
    bake::ProbeBakeSettings settings;
    settings.bounces = bounces;
    const bake::LevelBake lb = bake::prepare_level_bake(level, settings, bake::kDefaultProbeSpacing, probes);
    const bake::TraceScene scene(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
    std::printf("%s: %zu probes, %llu triangles, %zu lights, %zu suns, %u bounces\n", level.c_str(), lb.positions.size(),
                static_cast<unsigned long long>(scene.triangle_count()), lb.lights.lights.size(), lb.lights.suns.size(), bounces);
    nlohmann::json rows = nlohmann::json::array();
    auto run = [&](uint32_t samples, uint32_t threads, int times, bake::ProbeBake& last) {
      jobs::SchedulerConfig config;
      config.threads = threads;
      jobs::JobScheduler jobs(config);
      bake::ProbeBakeSettings s = settings;
      s.samples = samples;
      std::vector<double> seconds;
      for (int i = 0; i < times; ++i) {
        last = bake::bake_probes(jobs, scene, lb.lights, lb.positions, s);
        seconds.push_back(last.seconds);
      }
      return std::pair{median(seconds), jobs.worker_count()};
    };
    bake::ProbeBake converged;
    const auto [converged_s, converged_workers] = run(converged_samples, 0, 1, converged);
    std::printf("converged: %u samples, %.2f s (%u workers), %.1f Mrays\n", converged_samples, converged_s, converged_workers,
                double(converged.rays) * 1e-6);
    rows.push_back({{"converged", true}, {"samples", converged_samples}, {"seconds", converged_s}, {"workers", converged_workers},
                    {"rays", converged.rays}, {"probes", lb.positions.size()}});
    std::printf("%8s %8s %10s %10s %10s\n", "samples", "workers", "seconds", "Mrays/s", "error");
    for (uint32_t samples : counts) {
      std::vector<uint32_t> worker_counts = {0};
      if (samples == counts.front() || samples == counts.back()) worker_counts.push_back(1);
      for (uint32_t threads : worker_counts) {
        bake::ProbeBake b;
        const auto [seconds, workers] = run(samples, threads, repeats, b);
        const double error = bake_error(b.probes, converged.probes);
        std::printf("%8u %8u %10.3f %10.2f %10.4f\n", samples, workers, seconds, double(b.rays) * 1e-6 / seconds, error);
        rows.push_back({{"samples", samples}, {"workers", workers}, {"seconds", seconds}, {"rays", b.rays}, {"error", error},
                        {"probes", lb.positions.size()}});
      }
    }
    std::ofstream(out) << rows.dump(1) << "\n";
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "probe_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
