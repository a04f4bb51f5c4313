// See culling.h. Planes from the rows of the view-projection (Gribb and Hartmann), normalised
// so the sphere test compares true distances.
#include "halogen/render/culling.h"

#include <algorithm>
#include <cmath>

namespace halogen::render {

Frustum frustum_from(const glm::mat4& m) {
  auto row = [&](int r) { return glm::vec4(m[0][r], m[1][r], m[2][r], m[3][r]); };
  Frustum f;
  f.planes[0] = row(3) + row(0);  // left
  f.planes[1] = row(3) - row(0);  // right
  f.planes[2] = row(3) + row(1);  // top or bottom (Y is flipped; both are present)
  f.planes[3] = row(3) - row(1);
  f.planes[4] = row(2);           // near: z >= 0 in Vulkan clip space
  f.planes[5] = row(3) - row(2);  // far: z <= w
  for (glm::vec4& p : f.planes) p /= std::max(glm::length(glm::vec3(p)), 1e-20f);
  return f;
}

void cull_spheres(std::span<const glm::vec4> spheres, const Frustum& frustum, std::span<uint8_t> visible) {
  const std::size_t n = std::min(spheres.size(), visible.size());
  for (std::size_t i = 0; i < n; ++i)
    visible[i] = sphere_visible(frustum, glm::vec3(spheres[i]), spheres[i].w) ? 1 : 0;
}

glm::vec4 bounding_sphere(const glm::vec3& box_min, const glm::vec3& box_max, const glm::mat4& world) {
  const glm::vec3 centre = glm::vec3(world * glm::vec4(0.5f * (box_min + box_max), 1.0f));
  const float local_radius = 0.5f * glm::length(box_max - box_min);
  const float scale = std::max({glm::length(glm::vec3(world[0])), glm::length(glm::vec3(world[1])),
                                glm::length(glm::vec3(world[2]))});
  return glm::vec4(centre, local_radius * scale);
}

Bounds transform_bounds(const Bounds& local, const glm::mat4& world) {
  Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 corner(c & 1 ? local.max.x : local.min.x, c & 2 ? local.max.y : local.min.y,
                           c & 4 ? local.max.z : local.min.z);
    const glm::vec3 p = glm::vec3(world * glm::vec4(corner, 1.0f));
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

void front_to_back_order(std::span<const DrawPart> parts, const glm::mat4& view, std::span<const Bounds> primitive_bounds,
                         std::vector<std::pair<float, uint32_t>>& order) {
  order.resize(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const uint32_t prim = parts[i].primitive;
    float key = INFINITY;
    if (prim < primitive_bounds.size()) {
      const Bounds b = transform_bounds(primitive_bounds[prim], view * parts[i].world);  // the camera at the origin
      const glm::vec3 nearest = glm::clamp(glm::vec3(0.0f), b.min, b.max);
      key = glm::dot(nearest, nearest);
    }
    order[i] = {std::isnan(key) ? INFINITY : key, static_cast<uint32_t>(i)};
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

}  // namespace halogen::render
