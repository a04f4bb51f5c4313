// The sandbox application behind halogen_sandbox (main.cpp parses the command line into
// Options): the device, the renderer, the level and its inputs, then the frame loop in a window
// or headless. Private to the executable.
#pragma once

#include <cstdint>
#include <string>

#include "halogen/render/deferred_renderer.h"

namespace halogen::sandbox {

struct Options {
  bool headless = false;
  bool lenient = false;  // glTF: load what can be loaded instead of refusing invalid files
  std::string out_dir = "out";
  std::string device;
  std::string scene;
  std::string post;  // a scene file whose "post" replaces the level's post-processing
  uint32_t width = 1280;
  uint32_t height = 720;
  uint32_t frames = 5;
  bool frames_given = false;
  double fps = 30.0;
  uint32_t window_frames = 0;  // 0: until closed
  uint32_t frames_in_flight = 2;
  // Samples per pixel (RendererDesc::samples); 0 `auto`: chosen at start-up from the level's
  // first frame timed on this device (render::pick_sample_count against target_frame_ms). Not
  // given: auto in a window, 1 headless (whose frames must not depend on the device's speed).
  uint32_t msaa = 0;
  uint32_t workers = 0;  // job system threads (0: one per hardware thread)
  bool loop_replay = false;  // start the replay's inputs again when they run out
  uint32_t soak_every = 0;   // headless: sample memory, Vulkan objects and frame time every N frames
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
  render::LightingMethod lighting = render::RendererSettings{}.lighting;  // adaptive
  double speed = 1.0;  // window mode: simulated seconds per real second
  // Multiplies every view's LOD bias (gameplay::ExtractionSettings::lod_bias): 1 draws each mesh
  // at the coarsest level within a pixel of the full one; a huge bias (1e6) draws every mesh at
  // full detail, as before LODs (the frame benchmark's baseline).
  float lod_bias = 1.0f;
  // The particles' target: 1 full size, 2 half, 4 quarter (render::RendererSettings).
  uint32_t particle_resolution = 1;
  std::string ibl = "map";  // map, sh or off
  std::string lightmaps = "bc3";  // bc3, half or off
  // Window mode: frames between two looks at the level's files for a hot reload (level_reload.h);
  // 0: never. Never with a replay or a recording.
  uint32_t reload_every = 30;
  // Window mode: dynamic resolution holds this frame time (ms) by scaling the render within
  // [min_render_scale, 1] of the window (dynamic_resolution.h); 0: the window's size always.
  double target_frame_ms = 33.0;
  float min_render_scale = 0.25f;
  // Window mode: at the close, every frame's interval and render scale as JSON here (the dynamic
  // resolution benchmark); empty: none.
  std::string frame_log;
};

// Runs the sandbox; returns the process's exit code. Throws on errors the caller prints.
int run_sandbox(const Options& opt);

}  // namespace halogen::sandbox
