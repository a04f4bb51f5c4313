// halogen_bake: bakes a level's (or any scene file's) static light with the CPU ray tracer and
// writes it next to the level, unless what is there already holds a bake of the same content
// (bake/probe_file.h: content hashes):
//   - SH light probes (bake/probes.h) into <level>.probes.json. Positions come from the file's
//     top-level "probes" list ([[x, y, z], ...]) and its glTF level's nodes marked "probe": true
//     (docs/LEVELS.md); a file with neither gets an automatic grid over
//     its geometry's bounds;
//   - lightmaps with per-texel sun occlusion (bake/lightmap.h) for the file's boxes and the
//     primitives of its models that have TEXCOORD_1 (their UVs), into
//     <level>.lightmap.json and <level>.lightmap_<page>.exr.
// Ctrl-C stops the bake and writes nothing more (every file goes through a rename).
//
//   halogen_bake assets/levels/industrial.json [--samples 1024] [--bounces 2] [--spacing 4]
//                [--max-probes 4096] [--texels-per-metre 4] [--lightmap-samples 64] [--direct-lights]
//                [--no-lightmaps] [--out PATH] [--force] [--no-progress]
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "halogen/bake/error.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/lightmap.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/probes.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

using namespace halogen;

std::atomic<bool> g_cancel{false};

void on_interrupt(int) { g_cancel.store(true); }

struct Options {
  std::string level, out;
  bake::ProbeBakeSettings probes = bake::level_probe_settings();
  bake::LightmapSettings lightmaps = bake::level_lightmap_settings();
  float spacing = bake::kDefaultProbeSpacing;
  uint32_t max_probes = bake::kDefaultMaxProbes;
  bool no_lightmaps = false, force = false, no_progress = false;
};

bake::RunControl control_for(bake::ProgressBar& bar) {
  bake::RunControl control;
  control.cancel = &g_cancel;
  control.progress = &bar;
  return control;
}

// 0 done or up to date, 130 cancelled.
int bake_probes(const Options& o, const bake::LevelBake& lb, const bake::TraceScene& traced, jobs::JobScheduler& jobs) {
  const std::string out = o.out.empty() ? lb.probe_file : o.out;
  if (lb.listed)
    std::printf("halogen_bake: %zu probes listed in %s\n", lb.positions.size(), o.level.c_str());
  else
    std::printf("halogen_bake: %s lists no probes: an automatic grid of %zu over its geometry's bounds (%.2f m apart at most)\n",
                o.level.c_str(), lb.positions.size(), o.spacing);
  if (!o.force) {
    try {
      if (const auto existing = bake::read_probe_file(out); existing && existing->content_hash == lb.content_hash) {
        std::printf("halogen_bake: %s is up to date (content %s); not rebaked (--force bakes anyway)\n", out.c_str(),
                    bake::hash_hex(lb.content_hash).c_str());
        return 0;
      }
    } catch (const bake::Error& e) {
      std::printf("halogen_bake: rebaking over an unreadable file: %s\n", e.what());
    }
  }
  bake::ProgressBar bar("baking " + std::to_string(lb.positions.size()) + " probes",
                        bake::probe_work_items(lb.positions.size(), o.probes), !o.no_progress && bake::ProgressBar::stderr_is_terminal());
  const bake::ProbeBake result = bake::bake_probes(jobs, traced, lb.lights, lb.positions, o.probes, control_for(bar));
  bar.finish();
  if (!result.complete) {
    std::fprintf(stderr, "halogen_bake: cancelled; %s not written\n", out.c_str());
    return 130;
  }
  bake::ProbeFile file;
  file.content_hash = lb.content_hash;
  file.settings = o.probes;
  file.seconds = result.seconds;
  file.positions = lb.positions;
  file.probes = result.probes;
  bake::write_probe_file(out, file);
  std::printf("halogen_bake: baked %zu probes (%u samples, %u bounces) in %.2f s with %u workers, %.1f Mrays: %s\n",
              lb.positions.size(), o.probes.samples, o.probes.bounces, result.seconds, jobs.worker_count(),
              double(result.rays) * 1e-6, out.c_str());
  return 0;
}

int bake_lightmaps(const Options& o, const bake::LevelBake& lb, const bake::TraceScene& traced, jobs::JobScheduler& jobs) {
  if (lb.lightmap_parts.empty()) {
    std::printf("halogen_bake: %s has no boxes and no models with TEXCOORD_1: no lightmaps\n", o.level.c_str());
    return 0;
  }
  bake::LightmapSettings settings = o.lightmaps;
  settings.parts = lb.lightmap_parts;
  const uint64_t hash = bake::lightmap_content_hash(lb.scene.asset, lb.lights, settings);
  if (!o.force && bake::read_lightmap_hash(lb.lightmap_stem) == hash) {
    std::printf("halogen_bake: %s.lightmap.json is up to date (content %s); not rebaked\n", lb.lightmap_stem.c_str(),
                bake::hash_hex(hash).c_str());
    return 0;
  }
  const bake::LightmapLayout layout = bake::layout_lightmap(traced, settings);
  for (const std::string& w : layout.warnings) std::printf("halogen_bake: warning: %s\n", w.c_str());
  bake::ProgressBar bar("baking lightmaps of " + std::to_string(lb.lightmap_parts.size()) + " parts", bake::lightmap_work_items(layout),
                        !o.no_progress && bake::ProgressBar::stderr_is_terminal());
  const bake::Lightmap map = bake::bake_lightmap(jobs, traced, lb.lights, settings, control_for(bar));
  bar.finish();
  if (!map.complete) {
    std::fprintf(stderr, "halogen_bake: cancelled; %s.lightmap.json not written\n", lb.lightmap_stem.c_str());
    return 130;
  }
  bake::write_lightmap_files(lb.lightmap_stem, map, hash, settings);
  std::size_t covered = 0;
  for (uint8_t c : map.covered) covered += c;
  std::printf("halogen_bake: baked %zu charts, %zu texels on %u pages of %u (%u samples, %u bounces, sun occlusion %u rays) in "
              "%.2f s, %.1f Mrays: %s.lightmap.json\n",
              map.layout.charts.size(), covered, map.layout.pages, map.layout.page_size, settings.samples, settings.bounces,
              settings.sun_samples, map.seconds, double(map.rays) * 1e-6, lb.lightmap_stem.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"halogen_bake: bake a level's SH light probes and box lightmaps (path-traced, cached by content hash)"};
  Options o;
  app.add_option("level", o.level, "level or scene file (JSON)")->required()->check(CLI::ExistingFile);
  app.add_option("--samples", o.probes.samples, "sphere rays per probe")->check(CLI::Range(1u, 1u << 20));
  app.add_option("--bounces", o.probes.bounces, "surface bounces after the first hit (probes and lightmaps)")->check(CLI::Range(0u, 16u));
  app.add_option("--spacing", o.spacing, "automatic grid: metres between probes")->check(CLI::Range(0.25f, 100.0f));
  app.add_option("--max-probes", o.max_probes, "automatic grid: at most this many (the spacing widens)")->check(CLI::Range(1u, 1u << 20));
  app.add_option("--texels-per-metre", o.lightmaps.texels_per_metre, "lightmap density")->check(CLI::Range(0.25f, 64.0f));
  app.add_option("--lightmap-samples", o.lightmaps.samples, "indirect paths per lightmap texel")->check(CLI::Range(0u, 1u << 16));
  app.add_flag("--no-lightmaps", o.no_lightmaps, "probes only");
  bool direct = false;
  app.add_flag("--direct-lights", direct,
               "bake the lights' direct light too (the renderer adds it in real time: only for comparisons)");
  app.add_option("--out", o.out, "probe file (default: next to the level, <level>.probes.json)");
  app.add_flag("--force", o.force, "bake even when the files hold a bake of the same content");
  app.add_flag("--no-progress", o.no_progress, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  o.lightmaps.bounces = o.probes.bounces;
  o.probes.direct_lights = o.lightmaps.direct_lights = direct;
  try {
    const bake::LevelBake lb = bake::prepare_level_bake(o.level, o.probes, o.spacing, o.max_probes);
    if (lb.positions.empty()) {
      std::fprintf(stderr, "halogen_bake: %s: nothing to bake: no probes listed and no geometry to place a grid in\n", o.level.c_str());
      return 1;
    }
    const bake::TraceScene traced(lb.scene.asset, bake::TraceScene::instance_parts(lb.scene.asset));
    for (const std::string& w : traced.warnings()) std::printf("halogen_bake: warning: %s\n", w.c_str());
    std::printf("halogen_bake: %s: %llu triangles, %zu lights, %zu suns\n", o.level.c_str(),
                static_cast<unsigned long long>(traced.triangle_count()), lb.lights.lights.size(), lb.lights.suns.size());
    jobs::JobScheduler jobs(jobs::SchedulerConfig{});
    std::signal(SIGINT, on_interrupt);
    if (const int status = bake_probes(o, lb, traced, jobs); status != 0) return status;
    if (!o.no_lightmaps)
      if (const int status = bake_lightmaps(o, lb, traced, jobs); status != 0) return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen_bake: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
