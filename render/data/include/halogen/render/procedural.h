// Geometry made by the project rather than loaded: boxes and planes appended to a SceneAsset,
// for test scenes, benchmarks and the sandbox level's architecture.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

// Appends a material and returns its index.
uint32_t add_material(SceneAsset& scene, const MaterialAsset& material);

// How a box's faces are mapped to its material's textures.
struct BoxUvs {
  float tile_metres = 1.0f;    // one texture repeat spans this many metres
  bool world_aligned = false;  // false: each face's UVs start at its corner, in the box's own
                               // units; true: UVs are world metres along the face's edges from
                               // the world origin, so neighbouring boxes' tiles line up
};

// Appends an axis-aligned box mesh of the given half extents (centred on the origin, 24
// vertices with per-face normals, tangents and UVs) and one instance of it placed by `world`.
// Returns the mesh index.
uint32_t add_box(SceneAsset& scene, const glm::vec3& half_extents, const glm::mat4& world, uint32_t material,
                 const BoxUvs& uvs = {});

// A flat quad in the XZ plane facing +Y, size x size, one instance at `world`.
// A UV sphere of `rings` bands from pole to pole and `segments` around, centred on the origin
// under `world`, one mesh and instance.
uint32_t add_sphere(SceneAsset& scene, float radius, uint32_t rings, uint32_t segments, const glm::mat4& world,
                    uint32_t material);
uint32_t add_plane(SceneAsset& scene, float size, const glm::mat4& world, uint32_t material);

// The light-grid stress scene of the lighting-method comparison (bench/render/
// light_scaling_bench, tests/render/lighting_methods_test): a 24 m square floor of
// floor_tiles x floor_tiles meshes (the objects forward lighting culls lights against) with
// 32 pillars, seen from above at an angle, and `lights` point lights of
// fixed radius (kLightGridRadius) in a square grid over it (the count rounded up to a square),
// each the dimmer the denser the grid so the floor keeps about the same brightness.
constexpr float kLightGridRadius = 2.0f;
struct LightGrid {
  SceneAsset asset;
  View view;
  std::vector<LocalLight> lights;
};
LightGrid make_light_grid(uint32_t lights, float aspect, uint32_t floor_tiles = 8);

}  // namespace halogen::render
