// See app.h. SandboxApp's constructor sets everything up (device, renderer, level, inputs,
// replay checks); run_windowed() and run_headless() are the two frame loops; every frame's
// simulation, extraction and renderer calls run inside jobs, and the main thread orchestrates.
#include "app.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include <GLFW/glfw3.h>

#include "halogen/gameplay/components.h"
#include "halogen/render/context.h"
#include "halogen/render/error.h"
#include "halogen/render/frame_json.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/host_image.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/render/vk_owned.h"
#include "halogen/render/window.h"
#include "halogen/sandbox/autopilot.h"
#include "halogen/sandbox/debug_overlay.h"
#include "halogen/sandbox/dynamic_resolution.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/level_reload.h"
#include "halogen/sandbox/replay.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::sandbox {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Fails early, before any rendering, when the output folder cannot be created or written.
void check_output_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.halogen-write-test";
  FILE* f = ec ? nullptr : std::fopen(probe.c_str(), "wb");
  if (!f) throw render::Error("cannot write to output folder '" + dir + "'" + (ec ? ": " + ec.message() : ""));
  std::fclose(f);
  std::filesystem::remove(probe, ec);
}

// Resident memory of this process in MiB (/proc/self/statm), 0 where unreadable.
double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  if (!(statm >> size >> resident)) return 0.0;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// One soak sample after `frame` frames: resident memory, live Vulkan objects by kind, and the
// median frame time over the last `window` frames.
std::string soak_sample(uint32_t frame, const std::vector<double>& times, uint32_t window) {
  const std::vector<double> recent(times.end() - std::min<std::size_t>(window, times.size()), times.end());
  const render::VulkanObjectCounts v = render::live_vulkan_objects();
  char line[768];
  std::snprintf(line, sizeof line,
                "{\"frame\": %u, \"rss_mib\": %.2f, \"frame_ms_median\": %.3f, \"vulkan_objects\": {\"total\": %lld, "
                "\"buffers\": %lld, \"images\": %lld, \"image_views\": %lld, \"memory\": %lld, \"samplers\": %lld, "
                "\"pipelines\": %lld, \"pipeline_layouts\": %lld, \"descriptor_set_layouts\": %lld, "
                "\"descriptor_pools\": %lld, \"command_pools\": %lld, \"fences\": %lld, \"semaphores\": %lld, "
                "\"query_pools\": %lld}}",
                frame, resident_mib(), median(recent), (long long)v.total(), (long long)v.buffers, (long long)v.images,
                (long long)v.image_views, (long long)v.memory, (long long)v.samplers, (long long)v.pipelines,
                (long long)v.pipeline_layouts, (long long)v.descriptor_set_layouts, (long long)v.descriptor_pools,
                (long long)v.command_pools, (long long)v.fences, (long long)v.semaphores, (long long)v.query_pools);
  return line;
}

// The device's description; a headless run first checks that it can write its outputs.
render::ContextDesc context_desc(const Options& opt, bool windowed) {
  if (!windowed) check_output_folder(opt.out_dir);
  render::ContextDesc cd;
  cd.validation = opt.validation;
  cd.device_name = opt.device;
  if (windowed) {
    cd.instance_extensions = render::Window::required_instance_extensions();
    cd.swapchain = true;
  }
  return cd;
}

// What a headless run measured, frame by frame, for summary.json and the last lines it prints.
struct HeadlessRecord {
  std::vector<double> times;                 // frame_ms per frame
  std::vector<std::vector<double>> pass_ms;  // per pass, per frame
  std::vector<double> intervals;             // wall time between frames finishing: what a player sees
  std::vector<std::string> soak;             // --soak-every: one JSON object per sample
  render::FrameStats last;
  render::HostImage final_image;
  uint32_t frames_written = 0;
};

class SandboxApp {
 public:
  explicit SandboxApp(const Options& opt);
  int run() { return window_ ? run_windowed() : run_headless(); }

 private:
  gameplay::PlayerInput input_at(uint64_t tick, const std::function<gameplay::PlayerInput(uint64_t)>& live);
  void save_recording();
  void after_tick();
  void report_replay();
  void run_frame_jobs(const std::function<void()>& body);
  int run_windowed();
  int run_headless();
  uint32_t headless_frames() const;
  void write_outputs(const std::filesystem::path& out, const HeadlessRecord& rec);
  void write_soak(const std::filesystem::path& out, const HeadlessRecord& rec) const;
  void poll_reload();
  void upload_level(const Level& level);
  std::unique_ptr<render::GpuScene> upload_level(const Level& level, render::DeferredRenderer& renderer) const;
  void apply_settings(render::DeferredRenderer& renderer) const;
  void choose_msaa(render::RendererDesc rd);

  const Options& opt_;
  const bool windowed_;
  const Clock::time_point start_ = Clock::now();
  render::Context ctx_;
  const double context_ms_ = ms_since(start_);
  render::PipelineCache cache_;
  std::unique_ptr<render::Window> window_;
  std::unique_ptr<render::GpuScene> gpu_scene_;  // destroyed after the renderer, which waits for its frames
  std::unique_ptr<render::DeferredRenderer> renderer_;
  uint32_t msaa_ = 1;  // the renderer's samples per pixel (--msaa, or what auto chose)
  Replay replay_;  // the inputs played, and the hashes compared
  std::string replay_path_;
  Replay recording_;  // --record
  std::optional<Divergence> divergence_;
  uint64_t ticks_compared_ = 0;
  jobs::JobScheduler jobs_;
  std::unique_ptr<Game> game_;
  render::FrameDescription frame_;
  std::unique_ptr<LevelReloader> reloader_;  // window mode with a level file, no replay or recording
  std::string reload_notice_;
  bool reload_failed_ = false;
};

jobs::SchedulerConfig scheduler_config(const Options& opt) {
  jobs::SchedulerConfig c;
  c.threads = opt.workers;
  return c;
}

SandboxApp::SandboxApp(const Options& opt)
    : opt_(opt),
      windowed_(!opt.headless && render::display_available()),
      ctx_(context_desc(opt, windowed_)),
      cache_(ctx_, opt.no_pipeline_cache ? "" : render::PipelineCache::default_folder()),
      jobs_(scheduler_config(opt)) {
  const auto t_pipelines = Clock::now();
  render::RendererDesc rd{opt.width, opt.height};
  rd.frames_in_flight = opt.frames_in_flight;
  rd.samples = std::max(opt.msaa, 1u);  // auto: measured once the level is loaded (choose_msaa)
  if (windowed_) {
    window_ = std::make_unique<render::Window>(ctx_, "Halogen sandbox", opt.width, opt.height);
    rd.external_format = window_->format();
    rd.width = window_->width();
    rd.height = window_->height();
  }
  renderer_ = std::make_unique<render::DeferredRenderer>(ctx_, cache_, rd);
  apply_settings(*renderer_);
  cache_.save();
  const double t_pipeline_ms = ms_since(t_pipelines);

  const auto t_load = Clock::now();
  // A .json level or scene description (default: the industrial level), or a glTF framed and lit
  // as the smoke scene.
  const std::string default_level = render::asset_path("levels/industrial.json");
  const std::string scene_path = opt.scene.empty() ? default_level : opt.scene;
  const bool is_description = scene_path.size() > 5 && scene_path.ends_with(".json");
  const float start_aspect = float(rd.width) / float(rd.height);
  Level level = is_description
                    ? load_level(scene_path, start_aspect, render::GltfOptions{opt.lenient})
                    : make_level(render::smoke_scene(render::load_gltf(scene_path, render::GltfOptions{opt.lenient}),
                                                     start_aspect),
                                 start_aspect);
  // Inputs: a replay, the autopilot, or (window mode) the keyboard and mouse. A replay must
  // have been recorded in this level, as it is now, with this build's simulation settings.
  const std::string level_name = opt.scene.empty() ? "levels/industrial.json" : opt.scene;
  const uint64_t level_hash = level_content_hash(level);
  replay_path_ = opt.replay;
  if (replay_path_.empty() && !windowed_ && !opt.autopilot && opt.scene.empty())
    replay_path_ = render::asset_path("replays/demo.hreplay");
  if (!replay_path_.empty()) {
    replay_ = load_replay(replay_path_);
    check_compatible(replay_, replay_path_, level_name, level_hash, simulation_settings(replay_.tick_seconds));
    level.seed = replay_.seed;
  }
  recording_.level = level_name;
  recording_.level_hash = level_hash;
  recording_.seed = level.seed;
  recording_.settings = simulation_settings(recording_.tick_seconds);
  if (opt.lightmaps == "off") level.lightmap_bindings.clear();  // every object takes the IBL
  upload_level(level);
  std::printf("start-up: context %.0f ms, pipelines %.0f ms (cache %s, %zu bytes loaded), scene %.0f ms (of it LODs "
              "%.0f ms)\n",
              context_ms_, t_pipeline_ms, opt.no_pipeline_cache ? "off" : cache_.path().c_str(), cache_.loaded_bytes(),
              ms_since(t_load), level.lod_build_ms);
  game_ = std::make_unique<Game>(std::move(level), jobs_);
  {
    gameplay::ExtractionSettings extraction;
    extraction.lod_bias = opt.lod_bias;
    extraction.ibl = opt.ibl != "off";
    game_->set_extraction_settings(extraction);
  }
  if (!opt.post.empty()) game_->post_override() = render::load_scene_file(opt.post).post;
  game_->set_after_tick([this] { after_tick(); });
  msaa_ = rd.samples;
  if (opt.msaa == 0) choose_msaa(rd);
  if (windowed_ && is_description && opt.reload_every > 0 && replay_path_.empty() && opt.record.empty()) {
    ReloadOptions ro;
    ro.aspect = start_aspect;
    ro.gltf = render::GltfOptions{opt.lenient};
    ro.check_every = opt.reload_every;
    ro.lightmaps = opt.lightmaps != "off";
    reloader_ = std::make_unique<LevelReloader>(scene_path, *game_, ro);
    std::printf("hot reload: watching %zu files of '%s' every %u frames\n", reloader_->watched().size(),
                scene_path.c_str(), ro.check_every);
    std::fflush(stdout);
  }
}

// The level's geometry, its lightmaps (unless --lightmaps off) and decal kinds on the device.
void SandboxApp::upload_level(const Level& level) { gpu_scene_ = upload_level(level, *renderer_); }

std::unique_ptr<render::GpuScene> SandboxApp::upload_level(const Level& level, render::DeferredRenderer& renderer) const {
  auto scene = renderer.upload(level.asset, opt_.lightmaps == "off" ? nullptr : &level.lightmaps,
                               opt_.lightmaps == "half" ? render::LightmapFormat::half_float : render::LightmapFormat::yuv_bc3);
  if (!level.decals.kinds.empty()) renderer.set_decals(level.decals);
  return scene;
}

// The command line's renderer settings (--view, --lighting, --particle-resolution, --ibl).
void SandboxApp::apply_settings(render::DeferredRenderer& renderer) const {
  for (uint32_t v = 0; v < static_cast<uint32_t>(render::GBufferView::count); ++v)
    if (opt_.view == render::gbuffer_view_name(static_cast<render::GBufferView>(v)))
      renderer.settings().view = static_cast<render::GBufferView>(v);
  renderer.settings().lighting = opt_.lighting;
  renderer.settings().particle_resolution = opt_.particle_resolution;
  renderer.settings().ibl_map = opt_.ibl != "sh";
}

// --msaa auto: MSAA's default from measurement on this device (render::pick_sample_count). The
// level's first frame is timed at one sample (the renderer made with it), then at each higher
// count the device has while the count before fit the frame budget (--target-frame-ms), each
// in a renderer of its own with the level uploaded; the largest count that fit is kept, its
// renderer replacing the first. Prints what it measured. The extra extraction advances no tick.
void SandboxApp::choose_msaa(render::RendererDesc rd) {
  const double budget = opt_.target_frame_ms;
  run_frame_jobs([&] { game_->extract(float(rd.width) / float(rd.height), frame_, float(rd.height)); });
  const auto time = [&](render::DeferredRenderer& r, const render::GpuScene& scene) {
    std::vector<double> ms;
    for (int i = 0; i < 4; ++i) {
      const render::FrameStats st = r.render(frame_, scene);
      if (i > 0) ms.push_back(st.frame_ms);  // the first makes what the frame needs
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  std::vector<render::SampleCountTime> measured{{1, time(*renderer_, *gpu_scene_)}};
  for (const uint32_t samples : {2u, 4u, 8u}) {
    if (!(ctx_.info().sample_counts & samples)) continue;
    if (!(measured.back().frame_ms <= budget)) break;  // the last missed
    rd.samples = samples;
    auto candidate = std::make_unique<render::DeferredRenderer>(ctx_, cache_, rd);
    apply_settings(*candidate);
    auto scene = upload_level(game_->level(), *candidate);
    measured.push_back({samples, time(*candidate, *scene)});
    if (measured.back().frame_ms <= budget) {  // the best so far: it replaces the renderer
      gpu_scene_.reset();
      renderer_ = std::move(candidate);
      gpu_scene_ = std::move(scene);
    }
  }
  msaa_ = render::pick_sample_count(measured, budget);
  std::string report;
  for (const render::SampleCountTime& m : measured)
    report += (report.empty() ? "" : ", ") + std::to_string(m.samples) + "x " + std::to_string(int(m.frame_ms + 0.5)) + " ms";
  std::printf("msaa auto: the first frame took %s against a %.1f ms budget: %u sample%s\n", report.c_str(), budget, msaa_,
              msaa_ == 1 ? "" : "s");
  std::fflush(stdout);
  cache_.save();
}

// Window mode, between frames: a changed level on disk replaces the running one (its geometry
// uploaded anew once the device is idle); a broken edit is printed and shown, the level kept.
void SandboxApp::poll_reload() {
  if (!reloader_) return;
  const ReloadResult r = reloader_->poll(game_, jobs_);
  if (r.status == ReloadResult::Status::unchanged) return;
  reload_notice_ = r.message;
  reload_failed_ = r.status == ReloadResult::Status::failed;
  std::fprintf(reload_failed_ ? stderr : stdout, "%s%s\n", reload_failed_ ? "halogen: error: " : "", r.message.c_str());
  std::fflush(stdout);  // whoever follows the output sees it now, not at exit
  if (reload_failed_) return;
  renderer_->wait_idle();  // the old geometry may still be read by frames in flight
  upload_level(game_->level());
  game_->set_after_tick([this] { after_tick(); });
}

// Each tick's input: the replay's while it lasts (again from its start with --loop-replay), else
// the autopilot's or the live source's; recorded when asked.
gameplay::PlayerInput SandboxApp::input_at(uint64_t tick,
                                           const std::function<gameplay::PlayerInput(uint64_t)>& live) {
  const std::vector<gameplay::PlayerInput>& inputs = replay_.inputs;
  const bool looped = opt_.loop_replay && !inputs.empty();
  // Each loop starts where the replay did: the player back at the level's start (the rest of
  // the level, its decals, lights and scripts, runs on).
  const PlayerStart& start = game_->level().player;
  if (looped && tick > 0 && tick % inputs.size() == 0 && start.enabled) game_->place_player(start.position, start.yaw, start.pitch);
  const gameplay::PlayerInput in = looped                  ? inputs[tick % inputs.size()]
                                   : tick < inputs.size()  ? inputs[tick]
                                   : opt_.autopilot        ? demo_autopilot(tick)
                                                           : live(tick);
  if (!opt_.record.empty()) recording_.inputs.push_back(in);
  return in;
}

void SandboxApp::save_recording() {
  if (opt_.record.empty()) return;
  save_replay(recording_, opt_.record);
  std::printf("recorded %zu ticks into %s\n", recording_.inputs.size(), opt_.record.c_str());
}

// After every tick: the state hash, recorded and compared with the replay's.
void SandboxApp::after_tick() {
  const StateHash h = game_->state_hash();
  if (!opt_.record.empty()) recording_.hashes.push_back(h);
  const uint64_t t = game_->ticks();
  if (t == 0 || t > replay_.hashes.size()) return;
  ++ticks_compared_;
  if (divergence_) return;
  divergence_ = compare_to_recording(replay_, t, h);
  if (divergence_) std::printf("warning: replay '%s' %s\n", replay_path_.c_str(), divergence_->describe().c_str());
}

void SandboxApp::report_replay() {
  if (ticks_compared_ && !divergence_)
    std::printf("replay '%s': the state matched the recording at all %llu ticks\n", replay_path_.c_str(),
                static_cast<unsigned long long>(ticks_compared_));
}

void SandboxApp::run_frame_jobs(const std::function<void()>& body) {
  const jobs::JobStatus status = jobs_.run_main(body);
  if (!status.ok()) throw std::runtime_error(std::string("frame job failed: ") + status.message);
}

// The keyboard and mouse, the overlay (F1) and the captured cursor (Tab), for the window loop.
class WindowInput {
 public:
  WindowInput(GLFWwindow* glfw, bool captured) : glfw_(glfw), captured_(captured) {
    if (captured_) glfwSetInputMode(glfw_, GLFW_CURSOR, GLFW_CURSOR_DISABLED);
    glfwGetCursorPos(glfw_, &mouse_x_, &mouse_y_);
  }
  // Once per frame, after polling: toggles, and the mouse motion since the last frame.
  void update(DebugOverlay* overlay) {
    const bool f1 = key(GLFW_KEY_F1);
    if (overlay && f1 && !f1_was_down_) overlay->set_visible(!overlay->visible());
    f1_was_down_ = f1;
    const bool tab = key(GLFW_KEY_TAB);
    if (tab && !tab_was_down_) {
      captured_ = !captured_;
      glfwSetInputMode(glfw_, GLFW_CURSOR, captured_ ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
    }
    tab_was_down_ = tab;
    double mx = 0.0, my = 0.0;
    glfwGetCursorPos(glfw_, &mx, &my);
    if (captured_) look_ += glm::vec2(float(mx - mouse_x_), float(mouse_y_ - my)) * 0.0025f;
    mouse_x_ = mx;
    mouse_y_ = my;
  }
  // A tick's input; the frame's mouse motion goes to its first tick.
  gameplay::PlayerInput tick_input() {
    gameplay::PlayerInput in;
    if (!captured_) return in;
    in.move = {float(key(GLFW_KEY_D)) - float(key(GLFW_KEY_A)), float(key(GLFW_KEY_W)) - float(key(GLFW_KEY_S))};
    in.look_delta = look_;
    look_ = glm::vec2(0.0f);
    in.jump = key(GLFW_KEY_SPACE);
    in.crouch = key(GLFW_KEY_LEFT_CONTROL) || key(GLFW_KEY_C);
    in.fire = glfwGetMouseButton(glfw_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    in.use = key(GLFW_KEY_E);
    in.flashlight_toggle = key(GLFW_KEY_F);
    return in;
  }
  bool key(int k) const { return glfwGetKey(glfw_, k) == GLFW_PRESS; }

 private:
  GLFWwindow* glfw_;
  bool captured_;  // the mouse looks around; Tab frees it for the overlay
  bool f1_was_down_ = false, tab_was_down_ = false;
  double mouse_x_ = 0.0, mouse_y_ = 0.0;
  glm::vec2 look_{0.0f};
};

int SandboxApp::run_windowed() {
  render::Window& window = *window_;
  render::DeferredRenderer& renderer = *renderer_;
  std::unique_ptr<DebugOverlay> overlay;
  if (!opt_.no_overlay)
    overlay = std::make_unique<DebugOverlay>(ctx_, window.glfw(), window.format(), window.image_count());
  WindowInput input(window.glfw(), opt_.window_frames == 0);
  render::FrameStats stats;
  auto last = Clock::now();
  double frame_ms = 0.0;
  render::FrameTicket in_flight;  // the frame the device may still be rendering
  DynamicResolutionSettings dynamic_settings;
  dynamic_settings.target_ms = opt_.target_frame_ms;
  dynamic_settings.min_scale = std::min(opt_.min_render_scale, 1.0f);
  DynamicResolution dynamic(dynamic_settings);
  std::vector<std::pair<double, float>> frame_log;  // --frame-log: each frame's interval and scale
  for (uint32_t drawn = 0; !window.should_close();) {
    window.poll();
    if (input.key(GLFW_KEY_ESCAPE)) window.request_close();
    input.update(overlay.get());
    if (window.minimized()) {
      window.wait_events();
      last = Clock::now();
      continue;
    }
    const auto now = Clock::now();
    const double frame_seconds =
        opt_.speed * (opt_.window_frames ? 1.0 / opt_.fps : std::chrono::duration<double>(now - last).count());
    frame_ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    if (drawn > 1) dynamic.update(frame_ms);  // the first frames carry the start-up
    if (drawn > 0 && !opt_.frame_log.empty()) frame_log.push_back({frame_ms, dynamic.scale()});
    // --resize-test: grow the window a third of the way through, restore it at two thirds (the
    // swapchain, the renderer's targets and the overlay's framebuffers are rebuilt twice).
    if (opt_.resize_test && opt_.window_frames >= 3) {
      const uint32_t big_w = opt_.width * 3 / 2, big_h = opt_.height * 3 / 2;
      if (drawn == opt_.window_frames / 3 && window.width() == opt_.width) {
        window.set_size(big_w, big_h);
        std::printf("resized to %ux%u\n", big_w, big_h);
      }
      if (drawn == 2 * opt_.window_frames / 3 && window.width() != opt_.width) {
        window.set_size(opt_.width, opt_.height);
        std::printf("resized back to %ux%u\n", opt_.width, opt_.height);
      }
    }
    poll_reload();
    const bool final_frame = opt_.window_frames && drawn + 1 >= opt_.window_frames;
    if (final_frame && !opt_.screenshot.empty()) window.capture_next();
    bool drew = false;
    run_frame_jobs([&] {
      if (drawn > 0)
        game_->advance(frame_seconds, [&](uint64_t tick) { return input_at(tick, [&](uint64_t) { return input.tick_input(); }); });
      game_->extract(float(window.width()) / float(window.height()), frame_, float(dynamic.scaled(window.height())));
      if (overlay) {
        OverlayModel model;
        model.stats = &stats;
        model.extraction = &game_->extraction_stats();
        model.frame_ms = frame_ms;
        model.ticks = game_->ticks();
        model.render_width = dynamic.scaled(window.width());
        model.render_height = dynamic.scaled(window.height());
        model.render_scale = dynamic.scale();
        model.target_frame_ms = opt_.target_frame_ms;
        const ProbeCounts probes = count_probes(*game_->level().registry);
        model.probes = probes.probes;
        model.probes_baked = probes.baked;
        model.probe_state = game_->level().probe_bake.state.empty() ? nullptr : game_->level().probe_bake.state.c_str();
        model.lightmap_state = game_->level().lightmap_bake.state.c_str();
        model.lightmap_pages = static_cast<uint32_t>(game_->level().lightmaps.pages.size());
        model.reload_notice = reload_notice_.empty() ? nullptr : reload_notice_.c_str();
        model.reload_failed = reload_failed_;
        // The first sun's shadow toggles (used at once: the pointers do not outlive the call).
        game_->level().registry->view<gameplay::SunComponent>().each([&](gameplay::SunComponent& sun) {
          if (model.sun_shadows) return;
          model.sun_shadows = &sun.sun.cast_shadows;
          model.stabilize_cascades = &sun.sun.cascades.stabilize;
        });
        // The post toggles edit a copy of the frame's settings (without its LUTs); a change
        // becomes the extractor's override from the next frame on.
        const render::PostProcess& now = game_->post_override() ? *game_->post_override() : frame_.post;
        render::PostProcess post;
        post.exposure = now.exposure;
        post.tone = now.tone;
        post.white = now.white;
        post.bloom = now.bloom;
        post.color.enabled = now.color.enabled;
        post.color.near_grade = now.color.near_grade;
        post.color.far_grade = now.color.far_grade;
        post.color.near_depth = now.color.near_depth;
        post.color.far_depth = now.color.far_depth;
        post.color.lut_size = now.color.lut_size;
        post.grain = now.grain;
        post.motion_blur = now.motion_blur;
        post.dof = now.dof;
        post.lens = now.lens;
        bool post_changed = false;
        model.post = &post;
        model.post_changed = &post_changed;
        overlay->build(renderer.settings(), model);
        if (post_changed) game_->post_override() = std::move(post);
      }
      drew = window.draw([&](const render::ExternalTarget& target, uint32_t w, uint32_t h) {
        renderer.resize(dynamic.scaled(w), dynamic.scaled(h));  // the renderer blits it up to the window
        render::ExternalTarget t = target;
        if (overlay) t.overlay = overlay->recorder(target.view, w, h);
        const render::FrameTicket ticket = renderer.submit_to(frame_, *gpu_scene_, t);
        // The overlay shows the newest finished frame: the one before, while this one renders.
        if (in_flight.serial) stats = renderer.finish(in_flight).stats;
        in_flight = ticket;
      });
    });
    if (drew) ++drawn;
    if (final_frame && drew) {
      if (!opt_.screenshot.empty()) {
        render::write_image(window.last_capture(), opt_.screenshot);
        std::printf("wrote %s (window %ux%u)\n", opt_.screenshot.c_str(), window.width(), window.height());
      }
      break;
    }
  }
  renderer.wait_idle();
  save_recording();
  report_replay();
  if (!opt_.frame_log.empty()) {
    std::ofstream log(opt_.frame_log);
    log << "{\"width\": " << window.width() << ", \"height\": " << window.height()
        << ", \"target_frame_ms\": " << opt_.target_frame_ms << ", \"frames\": [";
    for (std::size_t i = 0; i < frame_log.size(); ++i)
      log << (i ? ", " : "") << "[" << frame_log[i].first << ", " << frame_log[i].second << "]";
    log << "]}\n";
    if (!log) throw render::Error("--frame-log '" + opt_.frame_log + "': cannot be written");
  }
  if (opt_.target_frame_ms > 0.0)
    std::printf("dynamic resolution: %u changes, last scale %.3f (render %ux%u), holding %.1f ms\n", dynamic.changes(),
                double(dynamic.scale()), dynamic.scaled(window.width()), dynamic.scaled(window.height()),
                opt_.target_frame_ms);
  std::printf("window closed after %llu ticks (%ux%u)\n", static_cast<unsigned long long>(game_->ticks()),
              window.width(), window.height());
  return 0;
}

// With a replay (or the autopilot) and no --frames, the run covers all of it.
uint32_t SandboxApp::headless_frames() const {
  const uint64_t scripted_ticks = !replay_.inputs.empty() ? replay_.inputs.size() : opt_.autopilot ? kDemoTicks : 0;
  const double ticks_per_frame = (1.0 / opt_.fps) / game_->tick_seconds();
  const uint32_t frames = opt_.frames_given || scripted_ticks == 0
                              ? opt_.frames
                              : static_cast<uint32_t>(std::ceil(double(scripted_ticks) / ticks_per_frame)) + 1;
  return std::max(frames, 1u);
}

// Frames in flight: frame i is simulated, extracted, recorded and submitted while the device
// still renders frame i - 1, whose result (statistics, GPU times, its image when one is kept)
// is taken after.
int SandboxApp::run_headless() {
  const std::filesystem::path out = std::filesystem::absolute(opt_.out_dir);
  if (opt_.frame_every > 0) std::filesystem::create_directories(out / "frames");
  render::DeferredRenderer& renderer = *renderer_;
  const uint32_t total = headless_frames();
  HeadlessRecord rec;
  auto take = [&](render::FrameResult result, uint32_t index) {
    rec.times.push_back(result.stats.frame_ms);
    rec.pass_ms.resize(result.stats.passes.size());
    for (std::size_t p = 0; p < result.stats.passes.size(); ++p) rec.pass_ms[p].push_back(result.stats.passes[p].gpu_ms);
    if (opt_.frame_every > 0 && index % opt_.frame_every == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05u.png", index);
      render::write_image(result.output, (out / "frames" / name).string());
      ++rec.frames_written;
    }
    if (index + 1 == total) rec.final_image = std::move(result.output);
    rec.last = std::move(result.stats);
    if (opt_.soak_every > 0 && (index + 1) % opt_.soak_every == 0) {
      rec.soak.push_back(soak_sample(index + 1, rec.times, opt_.soak_every));
      write_soak(out, rec);  // after every sample: a long run that is stopped keeps what it measured
    }
  };
  auto idle_input = [](uint64_t) { return gameplay::PlayerInput{}; };
  std::optional<std::pair<render::FrameTicket, uint32_t>> previous;
  auto last_done = Clock::now();
  for (uint32_t i = 0; i < total; ++i) {
    render::Capture capture;
    // A soak captures every frame, so each slot's readback buffer exists from the start (the
    // last frame's capture would otherwise show as one new buffer at the end).
    capture.output = (opt_.frame_every > 0 && i % opt_.frame_every == 0) || i + 1 == total || opt_.soak_every > 0;
    render::FrameTicket ticket;
    run_frame_jobs([&] {
      // Headless: a fixed frame time, so the run is the same on every machine.
      if (i > 0) game_->advance(1.0 / opt_.fps, [&](uint64_t tick) { return input_at(tick, idle_input); });
      game_->extract(float(opt_.width) / float(opt_.height), frame_, float(opt_.height));
      ticket = renderer.submit(frame_, *gpu_scene_, capture);
      if (previous) take(renderer.finish(previous->first), previous->second);
    });
    if (previous) {
      rec.intervals.push_back(ms_since(last_done));
      last_done = Clock::now();
    }
    previous = {ticket, i};
  }
  run_frame_jobs([&] { take(renderer.finish(previous->first), previous->second); });
  rec.intervals.push_back(ms_since(last_done));
  save_recording();
  report_replay();
  write_outputs(out, rec);
  return 0;
}

void SandboxApp::write_soak(const std::filesystem::path& out, const HeadlessRecord& rec) const {
  std::ofstream file(out / "soak.json");
  file << "{\"every\": " << opt_.soak_every << ", \"width\": " << opt_.width << ", \"height\": " << opt_.height
       << ", \"samples\": [\n";
  for (std::size_t i = 0; i < rec.soak.size(); ++i) file << (i ? ",\n" : "") << rec.soak[i];
  file << "\n]}\n";
}

// frame.png, summary.json, stats.json, frame.json and the pass graph; then the lines the run
// prints.
void SandboxApp::write_outputs(const std::filesystem::path& out, const HeadlessRecord& rec) {
  const render::FrameStats& last = rec.last;
  const std::string png = (out / "frame.png").string();
  render::write_image(rec.final_image, png);
  {
    std::ofstream summary(out / "summary.json");
    summary << "{\"frames\": " << rec.times.size() << ", \"ticks\": " << game_->ticks() << ", \"width\": " << opt_.width
            << ", \"height\": " << opt_.height << ", \"frames_in_flight\": " << renderer_->frames_in_flight() << ", \"msaa\": " << msaa_
            << ", \"frame_ms_median\": " << median(rec.times)
            << ", \"frame_interval_ms_median\": " << median(rec.intervals) << ", \"pass_gpu_ms_median\": {";
    for (std::size_t p = 0; p < last.passes.size(); ++p)
      summary << (p ? ", " : "") << "\"" << last.passes[p].name << "\": " << median(rec.pass_ms[p]);
    // Per frame, in order (the frame benchmark's percentiles and its plot over the replay).
    auto list = [&](const std::vector<double>& v) {
      summary << "[";
      for (std::size_t i = 0; i < v.size(); ++i) summary << (i ? ", " : "") << v[i];
      summary << "]";
    };
    summary << "}, \"lod_bias\": " << opt_.lod_bias << ", \"frame_ms\": ";
    list(rec.times);
    summary << ", \"frame_interval_ms\": ";
    list(rec.intervals);
    summary << ", \"pass_gpu_ms\": {";
    for (std::size_t p = 0; p < last.passes.size(); ++p) {
      summary << (p ? ", " : "") << "\"" << last.passes[p].name << "\": ";
      list(rec.pass_ms[p]);
    }
    summary << "}}\n";
  }
  const gameplay::ExtractionStats& extraction = game_->extraction_stats();
  const ProbeCounts probes = count_probes(*game_->level().registry);
  std::ofstream(out / "stats.json") << "{\"ticks\": " << game_->ticks() << ", \"extraction\": {\"objects\": " << extraction.objects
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
                                    << ", \"lod_coarser_objects\": " << extraction.lod_coarser_objects
                                    << ", \"cascade_lod_coarser_objects\": " << extraction.cascade_lod_coarser_objects
                                    << ", \"transparent_parts\": " << extraction.transparent_parts
                                    << ", \"particle_emitters\": " << extraction.particle_emitters
                                    << ", \"particle_emitters_culled\": " << extraction.particle_emitters_culled
                                    << ", \"particles\": " << extraction.particles
                                    << ", \"probes\": " << extraction.probes
                                    << ", \"ibl_objects\": " << extraction.ibl_objects
                                    << ", \"ibl_maps_reused\": " << extraction.ibl_maps_reused
                                    << "},\n\"probes\": {\"count\": " << probes.probes << ", \"baked\": " << probes.baked
                                    << ", \"state\": \"" << game_->level().probe_bake.state << "\", \"lightmaps\": \""
                                    << game_->level().lightmap_bake.state << "\", \"lightmap_pages\": "
                                    << game_->level().lightmaps.pages.size()
                                    << "},\n\"render\": " << render::stats_to_json(last) << "}\n";
  std::ofstream(out / "frame.json") << render::frame_to_json(frame_);
  // The last frame's pass graph (Graphviz: `dot -Tsvg frame_graph.dot`), and where asked.
  std::ofstream(out / "frame_graph.dot") << renderer_->frame_graph_dot();
  if (!opt_.dump_graph.empty()) std::ofstream(opt_.dump_graph) << renderer_->frame_graph_dot();
  std::printf("wrote %s, %u frames in %s (statistics: %s, summary: %s)\n", png.c_str(), rec.frames_written,
              (out / "frames").c_str(), (out / "stats.json").c_str(), (out / "summary.json").c_str());
  std::printf("objects %u (culled %u), lights %u (culled %u, lit nothing %u), probes %u (baked %u)\n", extraction.objects,
              extraction.objects_culled, extraction.lights, extraction.lights_culled, last.lights_lit_nothing, probes.probes,
              probes.baked);
  std::printf("frame time: median %.2f ms over %zu frames at %ux%u (GPU medians: ", median(rec.times), rec.times.size(),
              opt_.width, opt_.height);
  for (std::size_t i = 0; i < last.passes.size(); ++i)
    std::printf("%s%s %.2f ms", i ? ", " : "", last.passes[i].name.c_str(), median(rec.pass_ms[i]));
  std::printf("; %u draws, %llu triangles)\n", last.draws, static_cast<unsigned long long>(last.triangles));
}

}  // namespace

int run_sandbox(const Options& opt) {
  SandboxApp app(opt);
  return app.run();
}

}  // namespace halogen::sandbox
