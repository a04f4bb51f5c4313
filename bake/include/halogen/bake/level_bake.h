// What the bake command bakes for a level (or any scene file, docs/SCENES.md): the loaded
// scene, its probe positions (the file's top-level "probes": [[x, y, z], ...], else the
// automatic grid over its geometry's bounds), its boxes (the lightmapped geometry), its static lights, the content hash of all of it,
// and where the result lives (<level>.probes.json beside it). Shared by tools/bake_level.cpp
// and the test that checks the committed probe file of the default level is current.
#pragma once

#include <string>
#include <vector>

#include "halogen/bake/probes.h"
#include "halogen/render/scene_description.h"

namespace halogen::bake {

constexpr float kDefaultProbeSpacing = 4.0f;  // metres between automatic probes
constexpr uint32_t kDefaultMaxProbes = 4096;

struct LevelBake {
  render::LoadedScene scene;
  std::vector<glm::vec3> positions;
  bool listed = false;  // positions from the file's "probes" (false: the automatic grid)
  StaticLights lights;
  ProbeBakeSettings settings;
  uint64_t content_hash = 0;
  std::string probe_file;  // <level without .json>.probes.json
  // Lightmaps: the TraceScene's parts (TraceScene::instance_parts order) of the file's boxes,
  // the only geometry charted; and the stem of the lightmap files (<level without .json>).
  std::vector<uint32_t> box_parts;
  std::string lightmap_stem;
};

// Throws render::Error (the scene loader's, naming the file and field) or bake::Error (a
// "probes" entry that is not [x, y, z], naming it).
LevelBake prepare_level_bake(const std::string& level, const ProbeBakeSettings& settings,
                             float spacing = kDefaultProbeSpacing, uint32_t max_probes = kDefaultMaxProbes);

}  // namespace halogen::bake
