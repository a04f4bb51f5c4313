// Geometry made by the project rather than loaded: boxes and planes appended to a SceneAsset,
// for test scenes, benchmarks and the sandbox level's architecture.
#pragma once

#include <glm/glm.hpp>

#include "halogen/render/scene_asset.h"

namespace halogen::render {

// Appends a material and returns its index.
uint32_t add_material(SceneAsset& scene, const MaterialAsset& material);

// Appends an axis-aligned box mesh of the given half extents (centred on the origin, 24
// vertices with per-face normals, tangents and UVs in world units) and one instance of it
// placed by `world`. Returns the mesh index.
uint32_t add_box(SceneAsset& scene, const glm::vec3& half_extents, const glm::mat4& world, uint32_t material);

// A flat quad in the XZ plane facing +Y, size x size, one instance at `world`.
uint32_t add_plane(SceneAsset& scene, float size, const glm::mat4& world, uint32_t material);

}  // namespace halogen::render
