// halogen_bake: bakes a level's (or any scene file's) light probes with the CPU ray tracer
// (bake/probes.h) and writes them next to it as <level>.probes.json, unless the file there
// already holds a bake of the same content (bake/probe_file.h: the content hash). Probe
// positions come from the file's top-level "probes" list ([[x, y, z], ...]); a file without one
// gets an automatic grid over its geometry's bounds. Ctrl-C stops the bake and writes nothing.
//
//   halogen_bake assets/levels/industrial.json [--samples 1024] [--bounces 2] [--spacing 4]
//                [--max-probes 4096] [--out PATH] [--force] [--no-progress]
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "halogen/bake/error.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/probes.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

std::atomic<bool> g_cancel{false};

void on_interrupt(int) { g_cancel.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace halogen;
  CLI::App app{"halogen_bake: bake a level's SH light probes (path-traced, cached by content hash)"};
  std::string level, out;
  bake::ProbeBakeSettings settings;
  float spacing = bake::kDefaultProbeSpacing;
  uint32_t max_probes = bake::kDefaultMaxProbes;
  bool force = false, no_progress = false;
  app.add_option("level", level, "level or scene file (JSON)")->required()->check(CLI::ExistingFile);
  app.add_option("--samples", settings.samples, "sphere rays per probe")->check(CLI::Range(1u, 1u << 20));
  app.add_option("--bounces", settings.bounces, "surface bounces after the first hit")->check(CLI::Range(0u, 16u));
  app.add_option("--spacing", spacing, "automatic grid: metres between probes")->check(CLI::Range(0.25f, 100.0f));
  app.add_option("--max-probes", max_probes, "automatic grid: at most this many (the spacing widens)")->check(CLI::Range(1u, 1u << 20));
  app.add_option("--out", out, "probe file (default: next to the level, <level>.probes.json)");
  app.add_flag("--force", force, "bake even when the file holds a bake of the same content");
  app.add_flag("--no-progress", no_progress, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  try {
    const bake::LevelBake level_bake = bake::prepare_level_bake(level, settings, spacing, max_probes);
    const std::vector<glm::vec3>& positions = level_bake.positions;
    const bake::StaticLights& lights = level_bake.lights;
    const render::LoadedScene& scene = level_bake.scene;
    const uint64_t hash = level_bake.content_hash;
    if (out.empty()) out = level_bake.probe_file;
    if (level_bake.listed)
      std::printf("halogen_bake: %zu probes listed in %s\n", positions.size(), level.c_str());
    else
      std::printf("halogen_bake: %s lists no probes: an automatic grid of %zu over its geometry's bounds (%.2f m apart at most)\n",
                  level.c_str(), positions.size(), spacing);
    if (positions.empty()) {
      std::fprintf(stderr, "halogen_bake: %s: nothing to bake: no probes listed and no geometry to place a grid in\n", level.c_str());
      return 1;
    }
    if (!force) {
      try {
        if (const auto existing = bake::read_probe_file(out); existing && existing->content_hash == hash) {
          std::printf("halogen_bake: %s is up to date (content %s); not rebaked (--force bakes anyway)\n", out.c_str(),
                      bake::hash_hex(hash).c_str());
          return 0;
        }
      } catch (const bake::Error& e) {
        std::printf("halogen_bake: rebaking over an unreadable file: %s\n", e.what());
      }
    }
    const bake::TraceScene traced(scene.asset, bake::TraceScene::instance_parts(scene.asset));
    for (const std::string& w : traced.warnings()) std::printf("halogen_bake: warning: %s\n", w.c_str());
    jobs::JobScheduler jobs(jobs::SchedulerConfig{});
    bake::ProgressBar bar("baking " + std::to_string(positions.size()) + " probes", bake::probe_work_items(positions.size(), settings),
                          !no_progress && bake::ProgressBar::stderr_is_terminal());
    bake::RunControl control;
    control.cancel = &g_cancel;
    control.progress = &bar;
    std::signal(SIGINT, on_interrupt);
    const bake::ProbeBake result = bake::bake_probes(jobs, traced, lights, positions, settings, control);
    bar.finish();
    if (!result.complete) {
      std::fprintf(stderr, "halogen_bake: cancelled; %s not written\n", out.c_str());
      return 130;
    }
    bake::ProbeFile file;
    file.content_hash = hash;
    file.settings = settings;
    file.seconds = result.seconds;
    file.positions = positions;
    file.probes = result.probes;
    bake::write_probe_file(out, file);
    std::printf("halogen_bake: baked %zu probes (%u samples, %u bounces, %llu triangles) in %.2f s with %u workers, %.1f Mrays: %s\n",
                positions.size(), settings.samples, settings.bounces, static_cast<unsigned long long>(traced.triangle_count()),
                result.seconds, jobs.worker_count(), double(result.rays) * 1e-6, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen_bake: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
