// halogen_replay: records, inspects and checks gameplay replays (docs/REPLAYS.md).
//   info REPLAY                          what a replay holds
//   record --autopilot NAME --out FILE   records one of the autopilots (autopilot.h); --trace
//                                        prints the player's path
//   check REPLAY --goldens DIR           replays it headless: every tick's state hash against the
//                                        recorded one, every frame marker's image against
//                                        DIR/<tick>_<name>.png; a table on stdout and an HTML
//                                        report (rendered, golden, diff side by side) on failure
//   update REPLAY --goldens DIR          the explicit refresh: re-records the state hashes and
//                                        the level's content hash, rewrites the goldens that
//                                        changed beyond their thresholds, lists every change
// The simulation runs every tick; only the marker frames are rendered (the renderer keeps no
// state between frames that changes an image, so a marker's frame needs no frames before it).
// Exit status: 0 all checks pass, 1 a check failed, 2 the input or the set-up is bad.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/host_image.h"
#include "halogen/render/image_compare.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/vk_check.h"
#include "halogen/sandbox/autopilot.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

namespace fs = std::filesystem;
using halogen::render::HostImage;
using halogen::sandbox::Replay;
using halogen::sandbox::ReplayMarker;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// DIR/checks.json: the frame size and thresholds of a replay's goldens, and why they are what
// they are (docs/REPLAYS.md). Every key is optional.
struct CheckSettings {
  uint32_t width = 320;
  uint32_t height = 180;
  halogen::render::ImageThresholds thresholds;
  std::string why;
  // A scene file (relative to DIR) whose "post" post-processes the marker frames, replacing the
  // level's (the simulation, and so the state hashes, are unaffected): a goldens folder of the
  // same replay seen through a graded look, grain included (tests/replays/stress_graded).
  std::string post;
};

CheckSettings load_check_settings(const fs::path& dir) {
  CheckSettings s;
  const fs::path path = dir / "checks.json";
  if (!fs::exists(path)) return s;
  auto fail = [&](const std::string& what) { throw halogen::render::Error("check settings '" + path.string() + "': " + what); };
  nlohmann::json j;
  try {
    std::ifstream f(path);
    j = nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail("expected an object");
  for (const auto& [key, value] : j.items()) {
    if (key == "width" || key == "height") {
      if (!value.is_number_unsigned() || value.get<uint32_t>() < 16 || value.get<uint32_t>() > 4096)
        fail(key + ": expected a whole number in [16, 4096]");
      (key == "width" ? s.width : s.height) = value.get<uint32_t>();
    } else if (key == "thresholds") {
      if (!value.is_object()) fail("thresholds: expected an object");
      for (const auto& [name, v] : value.items()) {
        if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 100.0)
          fail("thresholds." + name + ": expected a number in [0, 100]");
        if (name == "fail") s.thresholds.fail = v.get<float>();
        else if (name == "fail_percent") s.thresholds.fail_percent = v.get<float>();
        else if (name == "hard_fail") s.thresholds.hard_fail = v.get<float>();
        else fail("thresholds." + name + ": unknown (fail, fail_percent, hard_fail)");
      }
    } else if (key == "why") {
      if (!value.is_string()) fail("why: expected a string");
      s.why = value.get<std::string>();
    } else if (key == "post") {
      if (!value.is_string() || value.get<std::string>().empty()) fail("post: expected a scene file's path");
      s.post = (dir / value.get<std::string>()).string();
      if (!fs::exists(s.post)) fail("post: '" + s.post + "' does not exist");
    } else {
      fail(key + ": unknown key (width, height, thresholds, why, post)");
    }
  }
  return s;
}

struct RunOptions {
  uint32_t workers = 0;
  uint32_t frames_in_flight = 2;
  bool validation = false;
  std::string device;
};

// One replay run: the simulation's hashes, the divergence if any, and the frame of every frame
// marker, keyed by "<tick>_<name>".
struct RunResult {
  Replay replay;
  halogen::sandbox::ReplayRun run;
  std::map<std::string, HostImage> frames;
  double simulate_seconds = 0.0;  // wall time of the whole run, rendering included
  double render_seconds = 0.0;    // of which drawing and reading back marker frames
  uint32_t workers = 0;
  uint64_t level_hash = 0;  // level_content_hash() of the level as it is now
};

std::string marker_key(const ReplayMarker& m) { return std::to_string(m.tick) + "_" + m.name; }

RunResult run(const std::string& replay_path, const CheckSettings& settings, const RunOptions& opt,
              bool check_level = true) {
  RunResult result;
  // update (check_level false) records the hashes again: ones over other parts are dropped.
  result.replay = halogen::sandbox::load_replay(
      replay_path, check_level ? halogen::sandbox::ForeignHashes::refuse : halogen::sandbox::ForeignHashes::drop);
  const Replay& replay = result.replay;
  const float aspect = float(settings.width) / float(settings.height);
  halogen::sandbox::Level level =
      check_level ? halogen::sandbox::load_replay_level(replay, replay_path, aspect)
                  : halogen::sandbox::load_level(halogen::sandbox::replay_level_path(replay), aspect);
  level.seed = replay.seed;
  result.level_hash = halogen::sandbox::level_content_hash(level);

  const bool any_frames = std::any_of(replay.markers.begin(), replay.markers.end(),
                                      [](const ReplayMarker& m) { return m.checks & halogen::sandbox::kCheckFrame; });
  std::unique_ptr<halogen::render::Context> ctx;
  std::unique_ptr<halogen::render::PipelineCache> cache;
  std::unique_ptr<halogen::render::DeferredRenderer> renderer;
  std::unique_ptr<halogen::render::GpuScene> scene;
  if (any_frames) {
    halogen::render::ContextDesc cd;
    cd.validation = opt.validation;
    cd.device_name = opt.device;
    ctx = std::make_unique<halogen::render::Context>(cd);
    cache = std::make_unique<halogen::render::PipelineCache>(*ctx, halogen::render::PipelineCache::default_folder());
    halogen::render::RendererDesc rd{settings.width, settings.height};
    rd.frames_in_flight = opt.frames_in_flight;
    renderer = std::make_unique<halogen::render::DeferredRenderer>(*ctx, *cache, rd);
    cache->save();
    scene = renderer->upload(level.asset, &level.lightmaps);
    if (!level.decals.kinds.empty()) renderer->set_decals(level.decals);
  }

  halogen::jobs::SchedulerConfig jc;
  jc.threads = opt.workers;
  halogen::jobs::JobScheduler jobs(jc);
  result.workers = jobs.worker_count();
  halogen::sandbox::Game game(std::move(level), jobs, replay.tick_seconds);
  if (!settings.post.empty()) game.post_override() = halogen::render::load_scene_file(settings.post).post;
  halogen::render::FrameDescription frame;
  const auto start = Clock::now();
  // A marker's frame is submitted and the simulation goes on while the device renders it; its
  // image is taken at the next marker (or the end), through the frame's own capture.
  std::optional<std::pair<halogen::render::FrameTicket, std::string>> in_flight;
  auto take_frame = [&] {
    if (!in_flight) return;
    const auto t0 = Clock::now();
    result.frames[in_flight->second] = renderer->finish(in_flight->first).output;
    result.render_seconds += seconds_since(t0);
    in_flight.reset();
  };
  const halogen::jobs::JobStatus status = jobs.run_main([&] {
    std::size_t next = 0;
    result.run = halogen::sandbox::run_replay(game, replay, [&](uint64_t tick) {
      for (; next < replay.markers.size() && replay.markers[next].tick <= tick; ++next) {
        const ReplayMarker& m = replay.markers[next];
        if (!(m.checks & halogen::sandbox::kCheckFrame)) continue;
        const auto t0 = Clock::now();
        game.extract_tick(aspect, frame, float(settings.height));
        halogen::render::Capture capture;
        capture.output = true;
        const halogen::render::FrameTicket ticket = renderer->submit(frame, *scene, capture);
        result.render_seconds += seconds_since(t0);
        take_frame();
        in_flight = {ticket, marker_key(m)};
      }
    });
    take_frame();
  });
  result.simulate_seconds = seconds_since(start);
  if (!status.ok()) throw std::runtime_error(std::string("replay job failed: ") + status.message);
  return result;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

struct Row {
  const ReplayMarker* marker = nullptr;
  std::string state;  // "match", "DIFFERS", "not recorded", "-"
  std::string frame;  // "pass", "FAIL", "no golden", "-"
  std::string detail;
  bool failed = false;
  std::string rendered_png, golden_png, diff_png;  // report-relative, failed frames only
};

// The HTML report a person opens: the settings, the divergence, the table, and for every
// failing frame its rendered, golden and difference images side by side.
void write_report(const fs::path& path, const std::string& replay_path, const fs::path& goldens,
                  const CheckSettings& settings, const RunResult& r, const std::vector<Row>& rows, bool failed) {
  const Replay& replay = r.replay;
  std::ofstream html(path);
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>Replay check: " << html_escape(replay_path)
       << "</title><style>body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}td,th{border:1px solid "
          "#999;padding:3px 8px;text-align:left}.fail{background:#fcc}.pass{background:#cfc}img{image-rendering:pixelated;"
          "width:480px;margin-right:6px}</style></head><body>\n";
  html << "<h1>" << (failed ? "FAILED" : "passed") << ": " << html_escape(replay_path) << "</h1>\n";
  html << "<p>" << replay.inputs.size() << " ticks, level " << html_escape(replay.level) << ", seed " << replay.seed << ", "
       << r.workers << " workers; goldens " << html_escape(goldens.string()) << " (" << settings.width << "x"
       << settings.height << ", thresholds fail " << settings.thresholds.fail << ", fail_percent "
       << settings.thresholds.fail_percent << " %, hard_fail " << settings.thresholds.hard_fail << ")"
       << (settings.why.empty() ? "" : "; " + html_escape(settings.why)) << "</p>\n";
  if (r.run.divergence) html << "<p class=\"fail\">" << html_escape(r.run.divergence->describe()) << "</p>\n";
  html << "<table><tr><th>tick</th><th>marker</th><th>state</th><th>frame</th><th>detail</th></tr>\n";
  for (const Row& row : rows)
    html << "<tr class=\"" << (row.failed ? "fail" : "pass") << "\"><td>" << row.marker->tick << "</td><td>"
         << html_escape(row.marker->name) << "</td><td>" << row.state << "</td><td>" << row.frame << "</td><td>"
         << html_escape(row.detail) << "</td></tr>\n";
  html << "</table>\n";
  for (const Row& row : rows) {
    if (row.rendered_png.empty()) continue;
    html << "<h2>" << row.marker->tick << " " << html_escape(row.marker->name) << "</h2><p>rendered, golden, |difference| x10</p><p>";
    for (const std::string& png : {row.rendered_png, row.golden_png, row.diff_png})
      if (!png.empty()) html << "<img src=\"" << png << "\" alt=\"" << png << "\">";
    html << "</p>\n";
  }
  html << "</body></html>\n";
}

int check(const std::string& replay_path, const fs::path& goldens, const std::string& report_dir,
          const std::string& frames_out, const std::string& hashes_out, const RunOptions& opt) {
  const CheckSettings settings = load_check_settings(goldens);
  const RunResult r = run(replay_path, settings, opt);
  const Replay& replay = r.replay;
  std::vector<Row> rows;
  bool failed = false;
  if (replay.hashes.empty()) {
    std::printf("error: replay '%s' has no recorded state hashes (record it again, or 'halogen_replay update' it)\n",
                replay_path.c_str());
    failed = true;
  }
  if (r.run.divergence) failed = true;
  fs::path report = report_dir.empty() ? fs::path() : fs::absolute(report_dir);
  if (!report.empty()) fs::create_directories(report);
  if (!frames_out.empty()) fs::create_directories(frames_out);

  for (const ReplayMarker& m : replay.markers) {
    Row row;
    row.marker = &m;
    row.state = "-";
    row.frame = "-";
    if (m.checks & halogen::sandbox::kCheckState) {
      if (m.tick > replay.hashes.size()) {
        row.state = "not recorded";
        row.failed = true;
      } else {
        const bool same = replay.hashes[m.tick - 1] == r.run.hashes[m.tick - 1];
        row.state = same ? "match" : "DIFFERS";
        if (!same) {
          row.failed = true;
          row.detail = "state " + hex(r.run.hashes[m.tick - 1].total) + ", recorded " + hex(replay.hashes[m.tick - 1].total);
        }
      }
    }
    if (m.checks & halogen::sandbox::kCheckFrame) {
      const std::string key = marker_key(m);
      const HostImage& image = r.frames.at(key);
      if (!frames_out.empty()) halogen::render::write_image(image, (fs::path(frames_out) / (key + ".png")).string());
      const fs::path golden_path = goldens / (key + ".png");
      HostImage golden;
      std::string why;
      if (!fs::exists(golden_path)) {
        why = "no golden " + golden_path.string() + " (create it with 'halogen_replay update')";
      } else {
        try {
          golden = halogen::render::read_image(golden_path.string());
        } catch (const halogen::render::Error& e) {
          why = std::string("golden unusable: ") + e.what();
        }
      }
      halogen::render::ImageComparison c;
      if (why.empty()) {
        c = halogen::render::compare_images(image, golden, settings.thresholds);
        why = c.message;
      }
      row.frame = c.passed ? "pass" : golden.empty() ? "no golden" : "FAIL";
      row.detail += (row.detail.empty() ? "" : "; ") + why;
      if (!c.passed) {
        row.failed = true;
        if (!report.empty()) {
          row.rendered_png = key + ".rendered.png";
          halogen::render::write_image(image, (report / row.rendered_png).string());
          if (!golden.empty()) {
            row.golden_png = key + ".golden.png";
            halogen::render::write_image(golden, (report / row.golden_png).string());
            if (golden.width == image.width && golden.height == image.height) {
              row.diff_png = key + ".diff.png";
              halogen::render::write_diff_image(image, golden, 10.0f, (report / row.diff_png).string());
            }
          }
        }
      }
    }
    failed = failed || row.failed;
    rows.push_back(std::move(row));
  }

  if (!hashes_out.empty()) {
    std::ofstream f(hashes_out);
    for (std::size_t t = 0; t < r.run.hashes.size(); ++t) f << t + 1 << " " << hex(r.run.hashes[t].total) << "\n";
  }

  // The table.
  std::printf("replay %s: %zu ticks (%.1f s of play), level %s, seed %llu, %u workers\n", replay_path.c_str(),
              replay.inputs.size(), double(replay.inputs.size()) * replay.tick_seconds, replay.level.c_str(),
              static_cast<unsigned long long>(replay.seed), r.workers);
  std::printf("%-8s %-24s %-13s %-10s %s\n", "tick", "marker", "state", "frame", "detail");
  for (const Row& row : rows)
    std::printf("%-8llu %-24s %-13s %-10s %s\n", static_cast<unsigned long long>(row.marker->tick), row.marker->name.c_str(),
                row.state.c_str(), row.frame.c_str(), row.detail.c_str());
  if (r.run.divergence)
    std::printf("DIVERGED: %s\n", r.run.divergence->describe().c_str());
  else if (!replay.hashes.empty())
    std::printf("state: all %zu tick hashes match the recording\n", replay.hashes.size());
  const double sim_only = r.simulate_seconds - r.render_seconds;
  std::printf("time: %.2f s (simulation %.2f s = %.0f ticks/s, %zu frames rendered in %.2f s)\n", r.simulate_seconds, sim_only,
              double(replay.inputs.size()) / std::max(sim_only, 1e-9), r.frames.size(), r.render_seconds);

  if (!report.empty()) {
    write_report(report / "index.html", replay_path, goldens, settings, r, rows, failed);
    if (failed) std::printf("report: %s\n", (report / "index.html").c_str());
  }
  std::printf("%s\n", failed ? "FAILED" : "passed");
  return failed ? 1 : 0;
}

int update(const std::string& replay_path, const fs::path& goldens, const RunOptions& opt) {
  const CheckSettings settings = load_check_settings(goldens);
  RunResult r = run(replay_path, settings, opt, /*check_level=*/false);
  Replay replay = r.replay;
  const uint64_t level_hash = r.level_hash;
  std::vector<std::string> changes;
  if (replay.level_hash != level_hash) changes.push_back("level content hash " + hex(replay.level_hash) + " -> " + hex(level_hash));
  const auto settings_now = halogen::sandbox::simulation_settings(replay.tick_seconds);
  if (replay.settings != settings_now) changes.push_back("simulation settings re-stamped from this build");
  if (replay.hashes.empty())
    changes.push_back("state hashes recorded (there were none)");
  else if (r.run.divergence)
    changes.push_back("state hashes re-recorded: the run now " + r.run.divergence->describe());
  replay.level_hash = level_hash;
  replay.settings = settings_now;
  replay.hashes = r.run.hashes;
  if (!changes.empty()) halogen::sandbox::save_replay(replay, replay_path);

  fs::create_directories(goldens);
  std::vector<std::string> wanted;
  for (const ReplayMarker& m : replay.markers) {
    if (!(m.checks & halogen::sandbox::kCheckFrame)) continue;
    const std::string key = marker_key(m);
    wanted.push_back(key + ".png");
    const fs::path path = goldens / (key + ".png");
    const HostImage& image = r.frames.at(key);
    if (!fs::exists(path)) {
      halogen::render::write_image(image, path.string());
      changes.push_back("new golden " + path.string());
      continue;
    }
    std::string before;
    bool write = true;
    try {
      const halogen::render::ImageComparison c =
          halogen::render::compare_images(image, halogen::render::read_image(path.string()), settings.thresholds);
      write = !c.passed;  // within thresholds: kept, so git shows only real changes
      before = c.message;
    } catch (const halogen::render::Error& e) {
      before = std::string("unreadable: ") + e.what();
    }
    if (write) {
      halogen::render::write_image(image, path.string());
      changes.push_back("changed golden " + path.string() + " (" + before + ")");
    }
  }
  for (const auto& entry : fs::directory_iterator(goldens)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".png" && std::find(wanted.begin(), wanted.end(), name) == wanted.end()) {
      fs::remove(entry.path());
      changes.push_back("removed golden " + entry.path().string() + " (no marker wants it)");
    }
  }
  std::printf("update %s: %s\n", replay_path.c_str(), changes.empty() ? "nothing changed" : "");
  for (const std::string& c : changes) std::printf("  %s\n", c.c_str());
  return 0;
}

int info(const std::string& replay_path) {
  const Replay replay = halogen::sandbox::load_replay(replay_path);
  const auto bytes = fs::file_size(replay_path);
  const double minutes = double(replay.inputs.size()) * replay.tick_seconds / 60.0;
  std::printf("replay %s: format 2, %llu bytes (%.0f bytes per minute of play)\n", replay_path.c_str(),
              static_cast<unsigned long long>(bytes), minutes > 0 ? double(bytes) / minutes : 0.0);
  std::printf("  level %s (content hash %s), seed %llu, tick %.6f s (%.0f Hz)\n", replay.level.c_str(),
              hex(replay.level_hash).c_str(), static_cast<unsigned long long>(replay.seed), replay.tick_seconds,
              1.0 / replay.tick_seconds);
  Replay bare = replay;  // the sizes of the sections, from what each adds to the file
  bare.hashes.clear();
  const std::size_t without_hashes = halogen::sandbox::serialize_replay(bare).size();
  bare.inputs.clear();
  bare.markers.clear();
  const std::size_t inputs = without_hashes - halogen::sandbox::serialize_replay(bare).size();
  std::printf("  inputs %zu bytes (%.0f per minute), state hashes %llu bytes (%.0f per minute)\n", inputs,
              minutes > 0 ? double(inputs) / minutes : 0.0, static_cast<unsigned long long>(bytes - without_hashes),
              minutes > 0 ? double(bytes - without_hashes) / minutes : 0.0);
  std::printf("  %zu ticks (%.1f s), %zu state hashes, %zu settings, %zu markers\n", replay.inputs.size(),
              double(replay.inputs.size()) * replay.tick_seconds, replay.hashes.size(), replay.settings.size(),
              replay.markers.size());
  for (const ReplayMarker& m : replay.markers)
    std::printf("  marker %-6llu %-24s %s%s\n", static_cast<unsigned long long>(m.tick), m.name.c_str(),
                m.checks & halogen::sandbox::kCheckFrame ? "frame " : "", m.checks & halogen::sandbox::kCheckState ? "state" : "");
  return 0;
}

int record(const std::string& name, const std::string& out, bool trace, const RunOptions& opt) {
  const halogen::sandbox::Autopilot* pilot = halogen::sandbox::find_autopilot(name);
  if (!pilot) {
    std::string names;
    for (const auto& a : halogen::sandbox::autopilots()) names += (names.empty() ? "" : ", ") + a.name;
    throw halogen::render::Error("no autopilot '" + name + "' (there are: " + names + ")");
  }
  halogen::jobs::SchedulerConfig jc;
  jc.threads = opt.workers;
  halogen::jobs::JobScheduler jobs(jc);
  Replay replay;
  const auto start = Clock::now();
  auto print_player = [&](uint64_t tick, const halogen::gameplay::PlayerState& p) {
    if (trace && tick % 30 == 0)
      std::printf("tick %5llu  feet (%7.2f %6.2f %7.2f)  yaw %6.2f  pitch %5.2f%s\n", static_cast<unsigned long long>(tick),
                  p.position.x, p.position.y, p.position.z, p.yaw, p.pitch, p.grounded ? "" : "  (in the air)");
  };
  const halogen::jobs::JobStatus status =
      jobs.run_main([&] { replay = halogen::sandbox::record_autopilot(*pilot, jobs, print_player); });
  if (!status.ok()) throw std::runtime_error(std::string("recording job failed: ") + status.message);
  halogen::sandbox::save_replay(replay, out);
  std::printf("recorded autopilot '%s' (%s): %zu ticks in %.2f s into %s (%llu bytes)\n", name.c_str(),
              pilot->description.c_str(), replay.inputs.size(), seconds_since(start), out.c_str(),
              static_cast<unsigned long long>(fs::file_size(out)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"halogen_replay: records, inspects and checks Halogen gameplay replays (docs/REPLAYS.md)"};
  app.require_subcommand(1);
  RunOptions opt;
  std::string replay_path, goldens, report, frames_out, hashes_out, autopilot, out;
  auto add_run_options = [&](CLI::App* c) {
    c->add_option("--workers", opt.workers, "job system threads (0: one per hardware thread)")->check(CLI::Range(0u, 256u));
    c->add_option("--frames-in-flight", opt.frames_in_flight, "frames submitted before the oldest must finish")
        ->check(CLI::Range(1u, halogen::render::kMaxFramesInFlight));
    c->add_flag("--validation", opt.validation, "enable the Vulkan validation layer (also HALOGEN_VALIDATION=1)");
    c->add_option("--device", opt.device, "Vulkan device name substring (also HALOGEN_DEVICE)");
  };
  CLI::App* info_cmd = app.add_subcommand("info", "what a replay holds");
  info_cmd->add_option("replay", replay_path, "the replay file")->required();
  CLI::App* record_cmd = app.add_subcommand("record", "record an autopilot's run into a replay");
  record_cmd->add_option("--autopilot", autopilot, "demo, corridor_walk, courtyard_fight or stress")->required();
  record_cmd->add_option("--out", out, "the replay file to write")->required();
  bool trace = false;
  record_cmd->add_flag("--trace", trace, "print where the player is every half second (to place markers)");
  add_run_options(record_cmd);
  CLI::App* check_cmd = app.add_subcommand("check", "replay and check state hashes and marker frames against goldens");
  check_cmd->add_option("replay", replay_path, "the replay file")->required();
  check_cmd->add_option("--goldens", goldens, "folder of <tick>_<marker>.png goldens and checks.json")->required();
  check_cmd->add_option("--report", report, "folder for the HTML report and failing frames");
  check_cmd->add_option("--frames-out", frames_out, "also write every marker frame here (determinism checks)");
  check_cmd->add_option("--hashes-out", hashes_out, "also write every tick's state hash here, one line per tick");
  add_run_options(check_cmd);
  CLI::App* update_cmd = app.add_subcommand("update", "re-record state hashes and refresh goldens, listing what changed");
  update_cmd->add_option("replay", replay_path, "the replay file")->required();
  update_cmd->add_option("--goldens", goldens, "folder of goldens")->required();
  add_run_options(update_cmd);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*info_cmd) return info(replay_path);
    if (*record_cmd) return record(autopilot, out, trace, opt);
    if (*check_cmd) return check(replay_path, goldens, report, frames_out, hashes_out, opt);
    if (*update_cmd) return update(replay_path, goldens, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen_replay: error: %s\n", e.what());
    return 2;
  }
  return 2;
}
