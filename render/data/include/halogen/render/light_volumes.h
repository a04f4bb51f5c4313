// Light volumes: the convex meshes lights are drawn as (point = sphere, spot = cone) and the
// per-light decisions the talk makes on the CPU before drawing them: where the volume goes,
// whether the camera is inside it, and how big it is on screen. Plain functions over plain
// data; DeferredRenderer calls them per light, tests call them directly.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"

namespace halogen::render {

struct VolumeMesh {
  std::vector<glm::vec3> vertices;
  std::vector<uint16_t> indices;  // counter-clockwise seen from outside
};

// A polyhedron that contains the unit sphere (every face at distance >= 1 from the centre).
VolumeMesh unit_sphere_volume(int subdivisions = 2);
// A pyramid-like cone, apex at the origin, axis -Z, height 1, containing the round cone of
// base radius 1 (its base polygon circumscribes the unit circle).
VolumeMesh unit_cone_volume(int segments = 16);

// Spots wider than this are drawn with the sphere volume: a cone that wide covers more screen.
constexpr float kMaxConeVolumeAngle = 1.15f;  // radians (about 66 degrees)

struct LightVolume {
  bool cone = false;             // false: sphere
  glm::mat4 world{1.0f};         // unit volume -> world
  bool camera_inside = false;    // the near plane may cut the volume: draw back faces instead
  float angular_size = 0.0f;     // approximate size on screen: 2 asin(r / d), radians
  bool marked = true;            // false: "very small" light, no stencil marking
};

// The light's approximate size on screen from `eye`: 2 asin(r / d) radians (pi inside it).
float light_angular_size(const LocalLight& light, const glm::vec3& eye);

// `camera_world_position` and `near_margin` (distance from the eye to the near plane's corner)
// decide whether the volume may be clipped by the near plane.
LightVolume light_volume(const LocalLight& light, const glm::vec3& camera_world_position, float near_margin);

// The spot light's shadow projection (world -> light clip, Vulkan depth 0..1): a perspective
// frustum along the spot's direction wide enough for its outer cone, from radius/100 to radius.
glm::mat4 spot_shadow_view_proj(const LocalLight& light);
// Its vertical (and horizontal) field of view: the outer cone plus a margin for the PCF footprint.
float spot_shadow_fov(const LocalLight& light);

// A point light's six cube-face projections (+X, -X, +Y, -Y, +Z, -Z), each a little wider than
// 90 degrees so the PCF taps near a face edge stay inside the face's tile.
std::array<glm::mat4, 6> point_shadow_view_projs(const LocalLight& light);
float point_shadow_fov();
constexpr uint32_t kCubeShadowTile = 341;  // 3 x 341 = 1023 <= 1024

// Spots wider than this cast no shadow: one perspective map cannot cover the cone.
constexpr float kMaxShadowedSpotAngle = 1.4f;  // radians (80 degrees)

// Shadow strength for a light of `angular_size` (0 for spots wider than kMaxShadowedSpotAngle): 1 above shadow_fade_start, 0 at or below
// shadow_off_size, linear in between (continuous, so a moving light never pops).
float shadow_strength(const LocalLight& light, float angular_size);

// Distance from the eye to a corner of the near plane for a symmetric perspective projection.
float near_plane_corner_distance(const glm::mat4& proj);

}  // namespace halogen::render
