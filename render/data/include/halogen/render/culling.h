// Frustum culling over plain arrays: the kernel the culling jobs run (spans in, spans out),
// for objects (bounding spheres) and lights (their volume's bounding sphere).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

// Six planes (xyz = inward normal, w = distance) of a view-projection with depth 0..1.
struct Frustum {
  std::array<glm::vec4, 6> planes;
};

Frustum frustum_from(const glm::mat4& view_proj);

inline bool sphere_visible(const Frustum& f, const glm::vec3& centre, float radius) {
  for (const glm::vec4& p : f.planes)
    if (glm::dot(glm::vec3(p), centre) + p.w < -radius) return false;
  return true;
}

// visible[i] = 1 when spheres[i] (xyz centre, w radius, world space) intersects the frustum.
void cull_spheres(std::span<const glm::vec4> spheres, const Frustum& frustum, std::span<uint8_t> visible);

// World-space bounding sphere of an object-space box under `world` (handles scale).
glm::vec4 bounding_sphere(const glm::vec3& box_min, const glm::vec3& box_max, const glm::mat4& world);

// World-space axis-aligned box around an object-space box `local` under `world` (its eight
// corners transformed).
Bounds transform_bounds(const Bounds& local, const glm::mat4& world);

// The order that draws a display list nearest first, so that the depth test rejects the
// fragments behind what was drawn before (lavapipe shades every fragment that passes: overdraw
// is what the geometry pass pays). The key: the distance from the camera to the nearest point of
// the part's primitive bounds under its world matrix, in view space (0 inside them: a floor one
// stands on comes first); equal keys keep their order, so the result depends on the frame
// alone. A part whose primitive has no entry in `primitive_bounds` goes last. `order` gets
// (key, index into parts) nearest first.
void front_to_back_order(std::span<const DrawPart> parts, const glm::mat4& view, std::span<const Bounds> primitive_bounds,
                         std::vector<std::pair<float, uint32_t>>& order);

}  // namespace halogen::render
