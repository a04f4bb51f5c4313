// Level: a scene description (render/scene_description.h) brought into the ECS: one entity per
// mesh instance (Transform + WorldTransform + MeshRenderer), per light and per sun, plus the
// DrawTree library and the camera. The sandbox's frame loop runs the ECS systems and the
// extraction jobs over it; the renderer only ever sees the FrameDescription they build.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/render/decal_set.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/lightmap_set.h"
#include "halogen/render/scene_description.h"

namespace halogen::sandbox {

// Where the player starts (level files: "player": {"position", "yaw_degrees", "pitch_degrees"};
// a glTF level: the node whose extras say "player_start", looking down its -Z).
struct PlayerStart {
  bool enabled = false;  // a level without "player" is seen from its fixed camera
  glm::vec3 position{0.0f};
  float yaw = 0.0f;    // radians; 0 looks down -Z
  float pitch = 0.0f;  // radians; > 0 looks up (the player clamps it to its max_pitch)
};

// A script the level attaches (an entry's extras "script", or the file's "scripts" list with no
// entity): Game gives it a ScriptComponent (or a level script) for the scripting layer.
struct ScriptAttachment {
  ecs::Entity entity = ecs::null_entity;  // null: a level script
  std::string path;  // as the level file writes it: relative to Level::script_root
  std::map<std::string, std::string> params;  // the entry's extras "params" (the script's `params`)
};

// An animated model (extras "animation": the clip name), for the skinning layer.
struct AnimationAttachment {
  ecs::Entity entity = ecs::null_entity;
  std::string clip;
};

// What the level loader found of the level's bake (bake::load_level_probes and
// load_level_lightmaps): the file, "baked", "missing", "stale" or "corrupt", and the warning.
struct BakeStatus {
  std::string file;
  std::string state;
  std::string message;  // empty when baked
};

struct Level {
  std::string source;                     // the file it came from ("" when built in code)
  render::SceneAsset asset;               // geometry and materials (instances unused)
  std::vector<render::DrawTree> trees;    // one per authored mesh (its LOD levels), then the weapon's
  // asset.indices[0, authored_indices) are the level's own geometry; the LOD levels' indices
  // (derived at load, render::build_lod_tree) follow. The content hash covers the first part.
  std::size_t authored_indices = std::numeric_limits<std::size_t>::max();
  double lod_build_ms = 0.0;  // building the LOD levels at load (wall clock)
  std::unique_ptr<ecs::Registry> registry = std::make_unique<ecs::Registry>();
  gameplay::CameraView camera;
  glm::vec3 ambient{0.03f};
  glm::vec3 background{0.0f};
  PlayerStart player;
  uint64_t seed = 1;  // the level's random seed (scripts, gameplay)
  std::string script_root;  // the level file's folder: script paths are relative to it
  std::vector<ScriptAttachment> scripts;
  std::vector<AnimationAttachment> animations;
  std::vector<ecs::Entity> instance_entities;  // per SceneAsset instance (skinned models find theirs)
  uint32_t weapon_tree = 0;  // the held weapon's placeholder model (a tree of `trees`)
  // The decal kinds ("decals": {"set": path}); empty: the level has none and spawns none.
  render::DecalSet decals;
  uint32_t impact_decal = 0;  // the kind a shot leaves (the set's "bullet_hole", else kind 0)
  // The pre-baked light (docs/BAKING.md "In the sandbox"), for a level loaded from a .json file:
  // one entity with a gameplay::ProbeComponent per probe position (the level's "probes", else
  // the automatic grid), its coefficients from <level>.probes.json when that matches the level;
  // the lightmaps of its boxes for the renderer (the geometry pass draws them), empty unless baked.
  BakeStatus probe_bake, lightmap_bake;
  render::LightmapSet lightmaps;
  // The lightmapped instances' bindings (gameplay::FrameExtractor::set_lightmaps), indexed by
  // their MeshRenderer::lightmaps; the renderer uploads `lightmaps` with the level's scene.
  std::vector<std::vector<gameplay::LightmapBinding>> lightmap_bindings;
};

// Brings a loaded scene into the ECS. Entries' extras (docs/LEVELS.md): "path" gives the
// entity a PathFollower, "script" and "animation" are collected for the layers that run them.
// A "gltf_level"'s nodes (render/gltf_level.h) become entities under their glTF parents, their
// extras checked strictly (unknown keys refused) and adding "emitter" and "player_start".
// `level_json` is the file's text (top-level "player", "seed", "scripts", "decals"); "" for none.
// Throws render::Error naming the file and the entry on malformed extras.
Level make_level(const render::LoadedScene& scene, float aspect, const std::string& level_json = "");

// The ProbeComponents in `registry`, and how many of them hold baked coefficients (the
// overlay's and stats.json's "probes").
struct ProbeCounts {
  uint32_t probes = 0;
  uint32_t baked = 0;
};
ProbeCounts count_probes(const ecs::Registry& registry);

// load_scene_file + make_level, reading the gameplay keys from the same file; models come from
// `models` when given (see render::ModelCache).
Level load_level(const std::string& path, float aspect, const render::GltfOptions& gltf = {},
                 render::ModelCache* models = nullptr);

}  // namespace halogen::sandbox
