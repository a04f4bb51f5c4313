// halogen_sandbox: README's main job. With a display it opens a window on the industrial level
// and the player plays (keyboard, mouse, debug overlay); headless (no display, or --headless) it
// plays the demo replay offscreen, writes frames and a summary and prints where. This file is the
// command line; app.cpp is the application.
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "app.h"
#include "halogen/render/deferred_renderer.h"

int main(int argc, char** argv) {
  halogen::sandbox::Options opt;
  CLI::App app{"Halogen sandbox: plays the industrial level in a window, or its demo replay headless"};
  app.add_flag("--headless", opt.headless, "render offscreen even when a display is present");
  app.add_flag("--lenient", opt.lenient,
               "glTF: load what can be loaded, with a warning per dropped part (default: invalid files are refused)");
  app.add_option("--out", opt.out_dir, "folder for frames and stats (headless)");
  app.add_option("--device", opt.device, "Vulkan device name substring (also HALOGEN_DEVICE)");
  app.add_option("--scene", opt.scene, "scene description (.json, docs/SCENES.md) or glTF file to show");
  app.add_option("--post", opt.post,
                 "post-processing from this scene file's \"post\" (docs/SCENES.md) instead of the level's, e.g. "
                 "assets/levels/industrial.post.json (the simulation and replays are unaffected)");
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
  std::string msaa = "";
  app.add_option("--msaa", msaa,
                 "samples per pixel of the G-buffer: 1 (off), 2, 4 or 8 where the device has them (lavapipe: 4), or "
                 "auto: the most whose first frame fits --target-frame-ms on this device (default: auto in a window, "
                 "1 headless; docs/RENDERING.md, \"MSAA\")")
      ->check(CLI::IsMember({"auto", "1", "2", "4", "8"}));
  app.add_option("--workers", opt.workers, "job system threads (0: one per hardware thread)")->check(CLI::Range(0u, 256u));
  app.add_flag("--loop-replay", opt.loop_replay,
               "play the replay's inputs again from the start when they run out, the player back at the level's start");
  app.add_option("--soak-every", opt.soak_every,
                 "headless: every N frames sample resident memory, live Vulkan objects and frame time into "
                 "<out>/soak.json (the soak test)");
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
  app.add_option("--lod-bias", opt.lod_bias,
                 "multiplies the LOD bias of every view: 1 (default) draws each mesh at the coarsest level within a "
                 "pixel of the full one, 1e6 draws every mesh at full detail")
      ->check(CLI::Range(0.01f, 1e9f));
  app.add_option("--particle-resolution", opt.particle_resolution,
                 "particles at full size (1), half (2) or quarter (4) resolution, composited by a depth-aware "
                 "upsample (docs/RENDERING.md, \"Particles\")")
      ->check(CLI::IsMember({1u, 2u, 4u}));
  app.add_option("--ibl", opt.ibl,
                 "dynamic objects' pre-baked light from the level's probes: map (the talk's 8x8 map per object, "
                 "default), sh (the nine coefficients per pixel) or off (the ambient term; docs/RENDERING.md, "
                 "\"Pre-baked light\")")
      ->check(CLI::IsMember({"map", "sh", "off"}));
  app.add_option("--lightmaps", opt.lightmaps,
                 "static geometry's baked light: bc3 (the talk's YUV in BC3, default), half (half floats) or off "
                 "(the probes light it too; docs/RENDERING.md, \"Lightmaps\")")
      ->check(CLI::IsMember({"bc3", "half", "off"}));
  app.add_option("--reload-every", opt.reload_every,
                 "window mode: every N frames look whether the level file, its glTF files or scripts changed on disk, "
                 "and reload the level, the player kept (0: never; off with --replay and --record; docs/LEVELS.md)");
  app.add_option("--target-frame-ms", opt.target_frame_ms,
                 "window mode: dynamic resolution holds this frame time by rendering at a smaller size and "
                 "upsampling to the window (default 33; 0: always the window's size; docs/RENDERING.md, "
                 "\"Dynamic resolution\")")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--min-render-scale", opt.min_render_scale,
                 "window mode: the smallest render dynamic resolution may use, as a fraction of the window's width "
                 "and height (default 0.25)")
      ->check(CLI::Range(0.05, 1.0));
  app.add_option("--frame-log", opt.frame_log,
                 "window mode: write every frame's interval (ms) and render scale here as JSON when the window closes");
  using halogen::render::LightingMethod;
  std::map<std::string, LightingMethod> methods;
  for (int m = 0; m < static_cast<int>(LightingMethod::count); ++m)
    methods[halogen::render::lighting_method_name(static_cast<LightingMethod>(m))] = static_cast<LightingMethod>(m);
  app.add_option("--lighting", opt.lighting,
                 "how local lights are shaded: adaptive (default: stencil volumes for a few lights and for the "
                 "shadowed ones, tiled for the rest), stencil_volumes (the talk's), full_screen, tiled, "
                 "forward_single_pass, forward_multi_pass (docs/RENDERING.md, \"Lighting methods\")")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  CLI11_PARSE(app, argc, argv);
  opt.frames_given = frames_option->count() > 0;
  opt.msaa = msaa.empty() ? (opt.headless ? 1u : 0u) : msaa == "auto" ? 0u : static_cast<uint32_t>(std::stoul(msaa));
  try {
    return halogen::sandbox::run_sandbox(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen: error: %s\n", e.what());
    return 1;
  }
}
