// A level's bake loaded at run time (the sandbox's level loader, docs/BAKING.md "In the
// sandbox"): the SH probes of `<level>.probes.json` and the lightmaps of `<level>.lightmap.json`
// and its pages, each taken only when its content hash matches the level as loaded now (the
// same hash the bake command writes: level_bake.h, probe_file.h). Otherwise the state says why
// (the file is missing, stale or corrupt) and `message` is a warning naming the file and the
// command that rebakes it; the level then runs without it (unbaked probes, no lightmaps: the
// ambient light only). Never throws for a bad bake file: a corrupt one is a message, not an
// error.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/sh.h"
#include "halogen/render/lightmap_set.h"
#include "halogen/render/scene_description.h"

namespace halogen::bake {

enum class BakeState { baked, missing, stale, corrupt };
const char* bake_state_name(BakeState state);

struct LevelProbes {
  // The level's probe positions: its "probes" list, else the automatic grid; or, when the
  // level lists none and the file's hash matches the positions it was baked at (a grid of
  // other --spacing or --max-probes), those.
  std::vector<glm::vec3> positions;
  float radius = 4.0f;    // the level's "probe_radius", else the grid's spacing (kDefaultProbeSpacing)
  std::vector<Sh9> sh;    // one per position when baked, else empty
  BakeState state = BakeState::missing;
  std::string file;       // <level>.probes.json
  std::string message;    // the warning; empty when baked
};

// `level_json`: the level file's text (scene.source is its path). A "probes" entry that is not
// [x, y, z], or a "probe_radius" that is not a number in (0, 1000], throws bake::Error naming it
// (the level is malformed, not its bake).
LevelProbes load_level_probes(const render::LoadedScene& scene, const std::string& level_json);

struct LevelLightmaps {
  render::LightmapSet set;  // empty unless baked
  BakeState state = BakeState::missing;
  std::string file;         // <level>.lightmap.json
  std::string message;
};

LevelLightmaps load_level_lightmaps(const render::LoadedScene& scene);

}  // namespace halogen::bake
