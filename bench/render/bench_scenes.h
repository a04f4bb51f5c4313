// The scenes the render benchmarks share (error_bench, msaa_bench): the sandbox level at a
// replay marker, FlightHelmet under the smoke test's sun, a field of FlightHelmets with LOD
// trees, a grid of 64 small point lights.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/scene_asset.h"

namespace halogen::bench {

using render::FrameDescription;

// A scene: its asset and one frame of it (the frame's aspect is the sizes' 16:9). Scenes from
// the sandbox also hold the frame extracted with other small-object thresholds for shadow
// maps (0: nothing skipped, the reference's; the default's is `frame`). `complete` adds what
// needs the uploaded scene (display lists built from the asset's instances).
struct Scene {
  std::string name;
  render::SceneAsset asset;
  FrameDescription frame;
  std::function<void(const Scene&, const render::GpuScene&, FrameDescription&)> complete;
  render::DecalSet decals;
  render::LightmapSet lightmaps;  // the sandbox level's, which its frame's lightmapped parts name
  std::map<float, FrameDescription> by_shadow_min_size;
  // Scenes with LOD trees: the frame with other LOD biases (the reference's: the finest level
  // everywhere; the default's is `frame`).
  std::map<float, FrameDescription> by_lod_bias;
};

constexpr float kReferenceLodBias = 1e6f;  // every object at its finest level

// The sandbox level of the replay `replay_file` (tests/replays) after `tick` ticks.
Scene sandbox_scene(const std::string& name, const std::string& replay_file, uint64_t tick);
// FlightHelmet under the smoke test's sun ("flighthelmet").
Scene helmet_scene();
// Ten FlightHelmets receding from the camera, each of its meshes with three simplified levels
// (meshoptimizer: 50, 25 and 10 % of the triangles, at 30, 15 and 7 % of the screen height),
// under the smoke test's sun ("lod_field").
Scene lod_field_scene();
// 64 small point lights over a floor ("light_grid_64").
Scene light_grid_scene();

}  // namespace halogen::bench
