// A level from one glTF (docs/LEVELS.md "A level from one glTF"): a content tool's export
// (Blender's, say) whose node hierarchy, meshes and KHR_lights_punctual lights become a scene's
// objects, each node keeping its parent, name and "extras" (the level's gameplay keys, read by
// sandbox::make_level). load_scene_file() calls append_gltf_level() for a file's "gltf_level";
// the light conversions are here so tests and tools convert the same way.
#pragma once

#include <string>

#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/scene_description.h"

namespace halogen::render {

// glTF lights are photometric (point and spot: luminous intensity in candela; directional:
// illuminance in lux); the engine's are not: an intensity multiplies the colour, and a local
// light fades as (1 - (d / radius)^2)^2 to zero at its radius instead of as 1 / d^2.
struct GltfLightUnits {
  // The illuminance one unit of engine intensity stands for: a directional light of E lux has
  // intensity E / lux_per_unit, a point or spot light of I cd the intensity of its illuminance
  // at 1 m, I / lux_per_unit.
  float lux_per_unit = 100.0f;
  // A point or spot light without a "range" ends where its inverse-square illuminance falls to
  // this: radius sqrt(I / cutoff_lux) metres (glTF's "range" is used as the radius when given).
  float cutoff_lux = 1.0f;
};

// KHR_lights_punctual point or spot light -> LocalLight: placed at the node's origin, shining
// down its -Z; spot cone half-angles as glTF gives them (the outer one at most 89 degrees, the
// engine's limit). Values past the engine's limits are clamped, each with a line in `warnings`.
LocalLight local_light_from_gltf(const LightAsset& light, const GltfLightUnits& units, std::vector<std::string>& warnings);
// A directional light -> a sun travelling down the node's -Z.
DirectionalLight sun_from_gltf(const LightAsset& light, const GltfLightUnits& units);

// Appends `gltf` (as load_gltf returned it) to `scene`: its geometry merged into scene.asset, one
// object per node of its default scene (parents first, SceneObject::parent linking them): a mesh
// node a model object, a node with a point or spot light (and no mesh) a light object, any other
// node a Kind::node object; a node with both a mesh and a light also gets a light object under
// its model object. Directional lights become scene.suns. A light node's extras "cast_shadows"
// (true or false) is the light's; the other extras keys are left for the level (make_level).
// The default scene's own extras (level-wide keys: seed, scripts) go to scene.gltf_level_extras.
// `use_camera`: the file's first camera becomes scene.camera. Throws render::Error naming the
// file and the node on a malformed "cast_shadows".
void append_gltf_level(LoadedScene& scene, const SceneAsset& gltf, const GltfLightUnits& units, bool use_camera);

}  // namespace halogen::render
