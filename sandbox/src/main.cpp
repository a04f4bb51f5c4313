// halogen_sandbox: README's main job. With a display it opens a window on the industrial level
// and the player plays (keyboard, mouse, debug overlay); headless (no display, or --headless) it
// plays the demo replay offscreen, writes frames and a summary and prints where.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <fstream>
#include <vector>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/frame_json.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/host_image.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/window.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/job_executor.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/sandbox/debug_overlay.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/autopilot.h"
#include "halogen/sandbox/replay.h"
#include "halogen/sandbox/replay_runner.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct Options {
  bool headless = false;
  bool lenient = false;  // glTF: load what can be loaded instead of refusing invalid files
  std::string out_dir = "out";
  std::string device;
  std::string scene;
  uint32_t width = 1280;
  uint32_t height = 720;
  uint32_t frames = 5;
  bool frames_given = false;
  double fps = 30.0;
  uint32_t window_frames = 0;  // 0: until closed
  uint32_t frames_in_flight = 2;
  uint32_t frame_every = 0;    // headless: write every Nth frame to <out>/frames (0: only the last)
  std::string screenshot;
  bool no_overlay = false;
  bool resize_test = false;
  std::string replay;   // play this replay's inputs
  std::string record;   // write the run's inputs here
  bool autopilot = false;  // inputs from the demo autopilot (records the demo replay)
  bool no_pipeline_cache = false;
  bool validation = false;
  std::string dump_graph;  // headless: the last frame's graph as Graphviz text
  std::string view = "final";
  halogen::render::LightingMethod lighting = halogen::render::LightingMethod::stencil_volumes;
  double speed = 1.0;  // window mode: simulated seconds per real second
};

// Fails early, before any rendering, when the output folder cannot be created or written.
void check_output_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.halogen-write-test";
  FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "wb");
  if (!f)
    throw halogen::render::Error("cannot write to output folder '" + dir + "'" + (ec ? ": " + ec.message() : ""));
  std::fclose(f);
  std::filesystem::remove(probe, ec);
}

int run(const Options& opt) {
  const auto t_start = Clock::now();
  const bool windowed = !opt.headless && halogen::render::display_available();
  if (!windowed) check_output_folder(opt.out_dir);

  halogen::render::ContextDesc cd;
  cd.validation = opt.validation;
  cd.device_name = opt.device;
  if (windowed) {
    cd.instance_extensions = halogen::render::Window::required_instance_extensions();
    cd.swapchain = true;
  }
  halogen::render::Context ctx(cd);
  const double t_context = ms_since(t_start);

  halogen::render::PipelineCache cache(ctx, opt.no_pipeline_cache ? "" : halogen::render::PipelineCache::default_folder());
  const auto t_pipelines = Clock::now();
  std::unique_ptr<halogen::render::Window> window;
  halogen::render::RendererDesc rd{opt.width, opt.height};
  rd.frames_in_flight = opt.frames_in_flight;
  if (windowed) {
    window = std::make_unique<halogen::render::Window>(ctx, "Halogen sandbox", opt.width, opt.height);
    rd.external_format = window->format();
    rd.width = window->width();
    rd.height = window->height();
  }
  halogen::render::DeferredRenderer renderer(ctx, cache, rd);
  for (uint32_t v = 0; v < static_cast<uint32_t>(halogen::render::GBufferView::count); ++v)
    if (opt.view == halogen::render::gbuffer_view_name(static_cast<halogen::render::GBufferView>(v)))
      renderer.settings().view = static_cast<halogen::render::GBufferView>(v);
  renderer.settings().lighting = opt.lighting;
  cache.save();
  const double t_pipeline_ms = ms_since(t_pipelines);

  const auto t_load = Clock::now();
  // A .json level or scene description (default: the industrial level), or a glTF framed and lit
  // as the smoke scene.
  const std::string default_level = halogen::render::asset_path("levels/industrial.json");
  const std::string scene_path = opt.scene.empty() ? default_level : opt.scene;
  const bool is_description = scene_path.size() > 5 && scene_path.ends_with(".json");
  const float start_aspect = float(rd.width) / float(rd.height);
  halogen::sandbox::Level level =
      is_description ? halogen::sandbox::load_level(scene_path, start_aspect, halogen::render::GltfOptions{opt.lenient})
                     : halogen::sandbox::make_level(
                           halogen::render::smoke_scene(
                               halogen::render::load_gltf(scene_path, halogen::render::GltfOptions{opt.lenient}),
                               start_aspect),
                           start_aspect);
  // Inputs: a replay, the autopilot, or (window mode) the keyboard and mouse. A replay must
  // have been recorded in this level, as it is now, with this build's simulation settings.
  const std::string level_name = opt.scene.empty() ? "levels/industrial.json" : opt.scene;
  const uint64_t level_hash = halogen::sandbox::level_content_hash(level);
  halogen::sandbox::Replay replay;
  std::string replay_path = opt.replay;
  if (replay_path.empty() && !windowed && !opt.autopilot && opt.scene.empty())
    replay_path = halogen::render::asset_path("replays/demo.hreplay");
  if (!replay_path.empty()) {
    replay = halogen::sandbox::load_replay(replay_path);
    halogen::sandbox::check_compatible(replay, replay_path, level_name, level_hash,
                                       halogen::sandbox::simulation_settings(replay.tick_seconds));
    level.seed = replay.seed;
  }
  halogen::sandbox::Replay recording;
  recording.level = level_name;
  recording.level_hash = level_hash;
  recording.seed = level.seed;
  recording.settings = halogen::sandbox::simulation_settings(recording.tick_seconds);
  const auto gpu_scene = renderer.upload(level.asset);
  if (!level.decals.kinds.empty()) renderer.set_decals(level.decals);
  const double t_load_ms = ms_since(t_load);

  std::printf("start-up: context %.0f ms, pipelines %.0f ms (cache %s, %zu bytes loaded), scene %.0f ms\n", t_context,
              t_pipeline_ms, opt.no_pipeline_cache ? "off" : cache.path().c_str(), cache.loaded_bytes(), t_load_ms);

  // Each tick's input: the replay's while it lasts, else the autopilot's or the live source's;
  // recorded when asked.
  auto idle_input = [](uint64_t) { return halogen::gameplay::PlayerInput{}; };
  auto input_at = [&](uint64_t tick, const std::function<halogen::gameplay::PlayerInput(uint64_t)>& live) {
    halogen::gameplay::PlayerInput in = tick < replay.inputs.size() ? replay.inputs[tick]
                                        : opt.autopilot             ? halogen::sandbox::demo_autopilot(tick)
                                                                    : live(tick);
    if (!opt.record.empty()) recording.inputs.push_back(in);
    return in;
  };
  auto save_recording = [&] {
    if (opt.record.empty()) return;
    halogen::sandbox::save_replay(recording, opt.record);
    std::printf("recorded %zu ticks into %s\n", recording.inputs.size(), opt.record.c_str());
  };
  // After every tick: the state hash, recorded and compared with the replay's.
  std::optional<halogen::sandbox::Divergence> divergence;
  uint64_t ticks_compared = 0;
  auto after_tick = [&](const halogen::sandbox::Game& g) {
    const halogen::sandbox::StateHash h = g.state_hash();
    if (!opt.record.empty()) recording.hashes.push_back(h);
    const uint64_t t = g.ticks();
    if (t == 0 || t > replay.hashes.size()) return;
    ++ticks_compared;
    if (divergence) return;
    divergence = halogen::sandbox::compare_to_recording(replay, t, h);
    if (divergence) std::printf("warning: replay '%s' %s\n", replay_path.c_str(), divergence->describe().c_str());
  };
  auto report_replay = [&] {
    if (ticks_compared && !divergence)
      std::printf("replay '%s': the state matched the recording at all %llu ticks\n", replay_path.c_str(),
                  static_cast<unsigned long long>(ticks_compared));
  };

  // The frame: simulation ticks (ECS systems on the job system), then extraction, then the
  // renderer, all inside jobs; the main thread only orchestrates and owns real time.
  halogen::jobs::JobScheduler jobs(halogen::jobs::SchedulerConfig{});
  halogen::sandbox::Game game(std::move(level), jobs);
  game.set_after_tick([&] { after_tick(game); });
  halogen::render::FrameDescription frame;
  auto run_frame_jobs = [&](const std::function<void()>& body) {
    const halogen::jobs::JobStatus status = jobs.run_main(body);
    if (!status.ok()) throw std::runtime_error(std::string("frame job failed: ") + status.message);
  };

  if (windowed) {
    std::unique_ptr<halogen::sandbox::DebugOverlay> overlay;
    if (!opt.no_overlay)
      overlay = std::make_unique<halogen::sandbox::DebugOverlay>(ctx, window->glfw(), window->format(),
                                                                 window->image_count());
    halogen::render::FrameStats stats;
    bool f1_was_down = false, tab_was_down = false;
    bool captured = opt.window_frames == 0;  // the mouse looks around; Tab frees it for the overlay
    GLFWwindow* glfw = window->glfw();
    if (captured) glfwSetInputMode(glfw, GLFW_CURSOR, GLFW_CURSOR_DISABLED);
    double mouse_x = 0.0, mouse_y = 0.0;
    glfwGetCursorPos(glfw, &mouse_x, &mouse_y);
    glm::vec2 look_this_frame{0.0f};
    auto key = [&](int k) { return glfwGetKey(glfw, k) == GLFW_PRESS; };
    auto live_input = [&](uint64_t) {
      halogen::gameplay::PlayerInput in;
      if (!captured) return in;
      in.move = {float(key(GLFW_KEY_D)) - float(key(GLFW_KEY_A)), float(key(GLFW_KEY_W)) - float(key(GLFW_KEY_S))};
      in.look_delta = look_this_frame;
      look_this_frame = glm::vec2(0.0f);  // the frame's mouse motion goes to its first tick
      in.jump = key(GLFW_KEY_SPACE);
      in.crouch = key(GLFW_KEY_LEFT_CONTROL) || key(GLFW_KEY_C);
      in.fire = glfwGetMouseButton(glfw, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      in.use = key(GLFW_KEY_E);
      in.flashlight_toggle = key(GLFW_KEY_F);
      return in;
    };
    auto last = Clock::now();
    double frame_ms = 0.0;
    halogen::render::FrameTicket in_flight;  // the frame the device may still be rendering
    for (uint32_t drawn = 0; !window->should_close();) {
      window->poll();
      if (glfwGetKey(window->glfw(), GLFW_KEY_ESCAPE) == GLFW_PRESS) window->request_close();
      const bool f1 = glfwGetKey(window->glfw(), GLFW_KEY_F1) == GLFW_PRESS;
      if (overlay && f1 && !f1_was_down) overlay->set_visible(!overlay->visible());
      f1_was_down = f1;
      const bool tab = glfwGetKey(window->glfw(), GLFW_KEY_TAB) == GLFW_PRESS;
      if (tab && !tab_was_down) {
        captured = !captured;
        glfwSetInputMode(glfw, GLFW_CURSOR, captured ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
      }
      tab_was_down = tab;
      double mx = 0.0, my = 0.0;
      glfwGetCursorPos(glfw, &mx, &my);
      if (captured) look_this_frame += glm::vec2(float(mx - mouse_x), float(mouse_y - my)) * 0.0025f;
      mouse_x = mx;
      mouse_y = my;
      if (window->minimized()) {
        window->wait_events();
        last = Clock::now();
        continue;
      }
      const auto now = Clock::now();
      const double frame_seconds =
          opt.speed * (opt.window_frames ? 1.0 / opt.fps : std::chrono::duration<double>(now - last).count());
      frame_ms = std::chrono::duration<double, std::milli>(now - last).count();
      last = now;
      // --resize-test: grow the window a third of the way through, restore it at two thirds (the
      // swapchain, the renderer's targets and the overlay's framebuffers are rebuilt twice).
      if (opt.resize_test && opt.window_frames >= 3) {
        const uint32_t big_w = opt.width * 3 / 2, big_h = opt.height * 3 / 2;
        if (drawn == opt.window_frames / 3 && window->width() == opt.width) {
          window->set_size(big_w, big_h);
          std::printf("resized to %ux%u\n", big_w, big_h);
        }
        if (drawn == 2 * opt.window_frames / 3 && window->width() != opt.width) {
          window->set_size(opt.width, opt.height);
          std::printf("resized back to %ux%u\n", opt.width, opt.height);
        }
      }
      const bool final_frame = opt.window_frames && drawn + 1 >= opt.window_frames;
      if (final_frame && !opt.screenshot.empty()) window->capture_next();
      bool drew = false;
      run_frame_jobs([&] {
        if (drawn > 0) game.advance(frame_seconds, [&](uint64_t tick) { return input_at(tick, live_input); });
        game.extract(float(window->width()) / float(window->height()), frame);
        if (overlay) {
          halogen::sandbox::OverlayModel model;
          model.stats = &stats;
          model.extraction = &game.extraction_stats();
          model.frame_ms = frame_ms;
          model.ticks = game.ticks();
          // The first sun's shadow toggles (used at once: the pointers do not outlive the call).
          game.level().registry->view<halogen::gameplay::SunComponent>().each([&](halogen::gameplay::SunComponent& sun) {
            if (model.sun_shadows) return;
            model.sun_shadows = &sun.sun.cast_shadows;
            model.stabilize_cascades = &sun.sun.cascades.stabilize;
          });
          overlay->build(renderer.settings(), model);
        }
        drew = window->draw([&](const halogen::render::ExternalTarget& target, uint32_t w, uint32_t h) {
          renderer.resize(w, h);
          halogen::render::ExternalTarget t = target;
          if (overlay) t.overlay = overlay->recorder(target.view, w, h);
          const halogen::render::FrameTicket ticket = renderer.submit_to(frame, *gpu_scene, t);
          // The overlay shows the newest finished frame: the one before, while this one renders.
          if (in_flight.serial) stats = renderer.finish(in_flight).stats;
          in_flight = ticket;
        });
      });
      if (drew) ++drawn;
      if (final_frame && drew) {
        if (!opt.screenshot.empty()) {
          halogen::render::write_image(window->last_capture(), opt.screenshot);
          std::printf("wrote %s (window %ux%u)\n", opt.screenshot.c_str(), window->width(), window->height());
        }
        break;
      }
    }
    renderer.wait_idle();
    save_recording();
    report_replay();
    std::printf("window closed after %llu ticks (%ux%u)\n", static_cast<unsigned long long>(game.ticks()),
                window->width(), window->height());
    return 0;
  }

  const std::filesystem::path out = std::filesystem::absolute(opt.out_dir);
  if (opt.frame_every > 0) std::filesystem::create_directories(out / "frames");
  std::vector<double> times;
  std::vector<std::vector<double>> pass_ms;  // per pass, per frame
  halogen::render::FrameStats last;
  uint32_t frames_written = 0;
  // With a replay (or the autopilot) and no --frames, the run covers all of it.
  const uint64_t scripted_ticks = !replay.inputs.empty() ? replay.inputs.size() : opt.autopilot ? halogen::sandbox::kDemoTicks : 0;
  const double ticks_per_frame = (1.0 / opt.fps) / game.tick_seconds();
  const uint32_t frames = opt.frames_given || scripted_ticks == 0
                              ? opt.frames
                              : static_cast<uint32_t>(std::ceil(double(scripted_ticks) / ticks_per_frame)) + 1;
  // Frames in flight: frame i is simulated, extracted, recorded and submitted while the device
  // still renders frame i - 1, whose result (statistics, GPU times, its image when one is kept)
  // is taken after.
  const uint32_t total = std::max(frames, 1u);
  std::vector<double> intervals;  // wall time between frames finishing: what a player sees
  halogen::render::HostImage final_image;
  auto take = [&](halogen::render::FrameResult result, uint32_t index) {
    times.push_back(result.stats.frame_ms);
    pass_ms.resize(result.stats.passes.size());
    for (std::size_t p = 0; p < result.stats.passes.size(); ++p) pass_ms[p].push_back(result.stats.passes[p].gpu_ms);
    if (opt.frame_every > 0 && index % opt.frame_every == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05u.png", index);
      halogen::render::write_image(result.output, (out / "frames" / name).string());
      ++frames_written;
    }
    if (index + 1 == total) final_image = std::move(result.output);
    last = std::move(result.stats);
  };
  std::optional<std::pair<halogen::render::FrameTicket, uint32_t>> previous;
  auto last_done = Clock::now();
  for (uint32_t i = 0; i < total; ++i) {
    halogen::render::Capture capture;
    capture.output = (opt.frame_every > 0 && i % opt.frame_every == 0) || i + 1 == total;
    halogen::render::FrameTicket ticket;
    run_frame_jobs([&] {
      // Headless: a fixed frame time, so the run is the same on every machine.
      if (i > 0) game.advance(1.0 / opt.fps, [&](uint64_t tick) { return input_at(tick, idle_input); });
      game.extract(float(opt.width) / float(opt.height), frame);
      ticket = renderer.submit(frame, *gpu_scene, capture);
      if (previous) take(renderer.finish(previous->first), previous->second);
    });
    if (previous) {
      intervals.push_back(std::chrono::duration<double, std::milli>(Clock::now() - last_done).count());
      last_done = Clock::now();
    }
    previous = {ticket, i};
  }
  run_frame_jobs([&] { take(renderer.finish(previous->first), previous->second); });
  intervals.push_back(std::chrono::duration<double, std::milli>(Clock::now() - last_done).count());
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  save_recording();
  report_replay();
  const std::string png = (out / "frame.png").string();
  halogen::render::write_image(final_image, png);
  {
    std::ofstream summary(out / "summary.json");
    summary << "{\"frames\": " << times.size() << ", \"ticks\": " << game.ticks() << ", \"width\": " << opt.width
            << ", \"height\": " << opt.height << ", \"frames_in_flight\": " << renderer.frames_in_flight()
            << ", \"frame_ms_median\": " << median(times) << ", \"frame_interval_ms_median\": " << median(intervals)
            << ", \"pass_gpu_ms_median\": {";
    for (std::size_t p = 0; p < last.passes.size(); ++p)
      summary << (p ? ", " : "") << "\"" << last.passes[p].name << "\": " << median(pass_ms[p]);
    summary << "}}\n";
  }
  const halogen::gameplay::ExtractionStats& extraction = game.extraction_stats();
  std::ofstream(out / "stats.json") << "{\"ticks\": " << game.ticks() << ", \"extraction\": {\"objects\": " << extraction.objects
                                    << ", \"objects_culled\": " << extraction.objects_culled
                                    << ", \"draw_parts\": " << extraction.draw_parts
                                    << ", \"lights\": " << extraction.lights
                                    << ", \"lights_culled\": " << extraction.lights_culled
                                    << ", \"suns\": " << extraction.suns
                                    << ", \"shadow_lists\": " << extraction.shadow_lists
                                    << ", \"shadow_parts\": " << extraction.shadow_parts
                                    << ", \"shadow_objects_culled\": " << extraction.shadow_objects_culled
                                    << ", \"shadow_objects_small\": " << extraction.shadow_objects_small
                                    << ", \"cascade_parts\": " << extraction.cascade_parts
                                    << ", \"cascade_objects_culled\": " << extraction.cascade_objects_culled
                                    << ", \"cascade_objects_small\": " << extraction.cascade_objects_small
                                    << "},\n\"render\": " << halogen::render::stats_to_json(last) << "}\n";
  std::ofstream(out / "frame.json") << halogen::render::frame_to_json(frame);
  // The last frame's pass graph (Graphviz: `dot -Tsvg frame_graph.dot`), and where asked.
  std::ofstream(out / "frame_graph.dot") << renderer.frame_graph_dot();
  if (!opt.dump_graph.empty()) std::ofstream(opt.dump_graph) << renderer.frame_graph_dot();
  std::printf("wrote %s, %u frames in %s (statistics: %s, summary: %s)\n", png.c_str(), frames_written,
              (out / "frames").c_str(), (out / "stats.json").c_str(), (out / "summary.json").c_str());
  std::printf("objects %u (culled %u), lights %u (culled %u, lit nothing %u)\n", extraction.objects,
              extraction.objects_culled, extraction.lights, extraction.lights_culled, last.lights_lit_nothing);
  std::printf("frame time: median %.2f ms over %zu frames at %ux%u (GPU medians: ", median(times), times.size(),
              opt.width, opt.height);
  for (std::size_t i = 0; i < last.passes.size(); ++i)
    std::printf("%s%s %.2f ms", i ? ", " : "", last.passes[i].name.c_str(), median(pass_ms[i]));
  std::printf("; %u draws, %llu triangles)\n", last.draws, static_cast<unsigned long long>(last.triangles));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Halogen sandbox: plays the industrial level in a window, or its demo replay headless"};
  app.add_flag("--headless", opt.headless, "render offscreen even when a display is present");
  app.add_flag("--lenient", opt.lenient,
               "glTF: load what can be loaded, with a warning per dropped part (default: invalid files are refused)");
  app.add_option("--out", opt.out_dir, "folder for frames and stats (headless)");
  app.add_option("--device", opt.device, "Vulkan device name substring (also HALOGEN_DEVICE)");
  app.add_option("--scene", opt.scene, "scene description (.json, docs/SCENES.md) or glTF file to show");
  app.add_option("--width", opt.width, "width in pixels")->check(CLI::Range(16u, 8192u));
  app.add_option("--height", opt.height, "height in pixels")->check(CLI::Range(16u, 8192u));
  CLI::Option* frames_option =
      app.add_option("--frames", opt.frames, "frames to render headless (default: the whole replay, else 5)")
          ->check(CLI::Range(1u, 100000u));
  app.add_option("--fps", opt.fps, "headless: simulated frames per second (the simulation ticks at 60 Hz)")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--frames-in-flight", opt.frames_in_flight,
                 "frames the CPU prepares while the device renders earlier ones (1: none)")
      ->check(CLI::Range(1u, halogen::render::kMaxFramesInFlight));
  app.add_option("--frame-every", opt.frame_every, "headless: also write every Nth frame to <out>/frames (0: off)");
  app.add_option("--window-frames", opt.window_frames,
                 "window mode: close after this many frames, each advancing 1/fps (tests); 0 runs until closed");
  app.add_option("--screenshot", opt.screenshot, "window mode: write the last frame's window image here (PNG)");
  app.add_flag("--no-overlay", opt.no_overlay, "window mode: no debug overlay");
  app.add_flag("--resize-test", opt.resize_test,
               "window mode with --window-frames: resize the window up and back during the run (tests)");
  app.add_option("--replay", opt.replay,
                 "play a recorded replay's inputs (headless default with the default level: assets/replays/demo.hreplay)");
  app.add_option("--record", opt.record, "record the run's inputs, one per tick, into this replay file");
  app.add_flag("--autopilot", opt.autopilot, "inputs from the demo autopilot (with --record: makes the demo replay)");
  app.add_flag("--no-pipeline-cache", opt.no_pipeline_cache, "neither read nor write the pipeline cache");
  app.add_option("--dump-graph", opt.dump_graph,
                 "headless: write the last frame's pass graph (Graphviz dot) here (always also <out>/frame_graph.dot)");
  app.add_flag("--validation", opt.validation, "enable the Vulkan validation layer (also HALOGEN_VALIDATION=1)");
  app.add_option("--view", opt.view, "what to show: the final image or one G-buffer channel")
      ->check(CLI::IsMember({"final", "albedo", "normals", "spec_power", "spec_intensity", "motion", "depth",
                             "sun_occlusion", "intensity", "cascades"}));
  app.add_option("--speed", opt.speed,
                 "window mode: simulated time per real time (a replay at 0.25 is slow motion; the simulation "
                 "still runs at most 8 ticks per frame)")
      ->check(CLI::Range(0.01, 100.0));
  using halogen::render::LightingMethod;
  std::map<std::string, LightingMethod> methods;
  for (int m = 0; m < static_cast<int>(LightingMethod::count); ++m)
    methods[halogen::render::lighting_method_name(static_cast<LightingMethod>(m))] = static_cast<LightingMethod>(m);
  app.add_option("--lighting", opt.lighting,
                 "how local lights are shaded: stencil_volumes (the talk's, default), full_screen, tiled, "
                 "forward_single_pass, forward_multi_pass (docs/RENDERING.md, \"Lighting methods\")")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  CLI11_PARSE(app, argc, argv);
  opt.frames_given = frames_option->count() > 0;
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen: error: %s\n", e.what());
    return 1;
  }
}
