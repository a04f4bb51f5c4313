// What the bake command bakes for a level (or any scene file, docs/SCENES.md): the loaded
// scene, its probe positions (the file's top-level "probes": [[x, y, z], ...] and its glTF
// level's "probe" nodes, else the automatic grid over its geometry's bounds), its lightmapped parts (boxes, and models with
// TEXCOORD_1), its static lights, the content hash of all of it,
// and where the result lives (<level>.probes.json beside it). Shared by tools/bake_level.cpp
// and the test that checks the committed probe file of the default level is current.
#pragma once

#include <string>
#include <vector>

#include "halogen/bake/lightmap.h"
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
  std::vector<uint32_t> lightmap_parts;
  std::string lightmap_stem;
};

// What halogen_bake bakes a level with unless told otherwise: the defaults, and no direct light
// (the renderer adds every light's direct light in real time; the bake holds what arrives
// through the scene: sky, emissive surfaces, bounces).
ProbeBakeSettings level_probe_settings();
LightmapSettings level_lightmap_settings();

// The positions a level lists into `out`: the file's "probes": [[x, y, z], ...] (of
// `level_json`, the file's text), then its glTF level's nodes whose extras say "probe": true,
// at the node's origin (docs/LEVELS.md); false when it lists none. Throws bake::Error naming
// the file and the entry or node that is not [x, y, z], not finite, or not a true/false.
bool listed_probe_positions(const render::LoadedScene& scene, const std::string& level_json, std::vector<glm::vec3>& out);

// The TraceScene::instance_parts indices of the lightmapped geometry: the scene's boxes, and
// the primitives of its models that have TEXCOORD_1 (models without it get no lightmap: the
// probes light them, as they will light dynamic objects).
std::vector<uint32_t> lightmap_parts(const render::LoadedScene& scene);

// `level` without its .json: the stem of the bake files beside it.
std::string bake_stem(const std::string& level);

// Throws render::Error (the scene loader's, naming the file and field) or bake::Error (a
// "probes" entry that is not [x, y, z], naming it).
LevelBake prepare_level_bake(const std::string& level, const ProbeBakeSettings& settings,
                             float spacing = kDefaultProbeSpacing, uint32_t max_probes = kDefaultMaxProbes);

}  // namespace halogen::bake
