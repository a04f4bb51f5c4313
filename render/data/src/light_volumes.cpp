// See light_volumes.h.
#include "halogen/render/light_volumes.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

namespace halogen::render {

VolumeMesh unit_sphere_volume(int subdivisions) {
  // Icosahedron, subdivided, pushed to the unit sphere, then scaled by 1 / inradius so the
  // faces lie outside the sphere instead of cutting into it.
  const float t = (1.0f + std::sqrt(5.0f)) * 0.5f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<uint16_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6,
                             7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7,
                             9, 8, 1};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint16_t, uint16_t>, uint16_t> mid;
    auto midpoint = [&](uint16_t a, uint16_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      const auto i = static_cast<uint16_t>(v.size() - 1);
      mid.emplace(key, i);
      return i;
    };
    std::vector<uint16_t> next;
    for (std::size_t i = 0; i < f.size(); i += 3) {
      const uint16_t a = f[i], b = f[i + 1], c = f[i + 2];
      const uint16_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f = std::move(next);
  }
  float inradius = 1.0f;
  for (std::size_t i = 0; i < f.size(); i += 3) {
    const glm::vec3 n = glm::normalize(glm::cross(v[f[i + 1]] - v[f[i]], v[f[i + 2]] - v[f[i]]));
    inradius = std::min(inradius, std::abs(glm::dot(n, v[f[i]])));
  }
  for (auto& p : v) p /= inradius;
  return {v, f};
}

VolumeMesh unit_cone_volume(int segments) {
  VolumeMesh m;
  const float r = 1.0f / std::cos(3.14159265f / float(segments));  // polygon around the unit circle
  m.vertices.push_back({0.0f, 0.0f, 0.0f});   // apex
  m.vertices.push_back({0.0f, 0.0f, -1.0f});  // base centre
  for (int i = 0; i < segments; ++i) {
    const float a = 2.0f * 3.14159265f * float(i) / float(segments);
    m.vertices.push_back({r * std::cos(a), r * std::sin(a), -1.0f});
  }
  for (int i = 0; i < segments; ++i) {
    const auto a = static_cast<uint16_t>(2 + i), b = static_cast<uint16_t>(2 + (i + 1) % segments);
    m.indices.insert(m.indices.end(), {0, a, b});  // side, outward-facing
    m.indices.insert(m.indices.end(), {1, b, a});  // base, facing -Z
  }
  return m;
}

glm::mat4 spot_shadow_view_proj(const LocalLight& light) {
  const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
  const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::mat4 view = glm::lookAt(light.position, light.position + dir, up);
  const float radius = std::max(light.radius, 1e-3f);
  const float znear = radius * 0.01f, zfar = radius;
  const float f = 1.0f / std::tan(0.5f * spot_shadow_fov(light));
  glm::mat4 p(0.0f);
  p[0][0] = f;
  p[1][1] = f;  // no Y flip: the map is only sampled, never shown
  p[2][2] = zfar / (znear - zfar);
  p[2][3] = -1.0f;
  p[3][2] = znear * zfar / (znear - zfar);
  return p * view;
}

float point_shadow_fov() {
  // tan(fov / 2) = 1 + 3 texels of a 341-texel tile: 3x3 PCF plus bilinear never leaves the tile.
  return 2.0f * std::atan(1.0f + 6.0f / float(kCubeShadowTile));
}

std::array<glm::mat4, 6> point_shadow_view_projs(const LocalLight& light) {
  const glm::vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const glm::vec3 ups[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
  const float radius = std::max(light.radius, 1e-3f);
  const float znear = radius * 0.01f, zfar = radius;
  const float f = 1.0f / std::tan(0.5f * point_shadow_fov());
  glm::mat4 p(0.0f);
  p[0][0] = f;
  p[1][1] = f;
  p[2][2] = zfar / (znear - zfar);
  p[2][3] = -1.0f;
  p[3][2] = znear * zfar / (znear - zfar);
  std::array<glm::mat4, 6> out;
  for (int i = 0; i < 6; ++i) out[i] = p * glm::lookAt(light.position, light.position + dirs[i], ups[i]);
  return out;
}

float spot_shadow_fov(const LocalLight& light) { return std::min(2.0f * light.outer_angle + 0.05f, 3.0f); }

float shadow_strength(const LocalLight& light, float angular_size) {
  if (!light.cast_shadows || angular_size <= light.shadow_off_size) return 0.0f;
  if (light.type == LocalLightType::spot && light.outer_angle > kMaxShadowedSpotAngle) return 0.0f;  // point: cube
  if (angular_size >= light.shadow_fade_start || light.shadow_fade_start <= light.shadow_off_size) return 1.0f;
  return (angular_size - light.shadow_off_size) / (light.shadow_fade_start - light.shadow_off_size);
}

float near_plane_corner_distance(const glm::mat4& proj) {
  // proj[0][0] = f / aspect, proj[1][1] = -f (Vulkan Y flip); near from the depth terms.
  const float znear = proj[3][2] / proj[2][2];  // for the 0..1 depth projection: n*f/(n-f) / (f/(n-f))
  const float tx = 1.0f / std::abs(proj[0][0]);
  const float ty = 1.0f / std::abs(proj[1][1]);
  return std::abs(znear) * std::sqrt(1.0f + tx * tx + ty * ty);
}

float light_angular_size(const LocalLight& light, const glm::vec3& eye) {
  const float radius = std::max(light.radius, 1e-4f);
  const float distance = glm::length(eye - light.position);
  return distance > radius ? 2.0f * std::asin(radius / distance) : 3.14159265f;
}

LightVolume light_volume(const LocalLight& light, const glm::vec3& eye, float near_margin) {
  LightVolume v;
  const float radius = std::max(light.radius, 1e-4f);
  const float distance = glm::length(eye - light.position);
  v.angular_size = light_angular_size(light, eye);
  v.cone = light.type == LocalLightType::spot && light.outer_angle <= kMaxConeVolumeAngle;
  if (v.cone) {
    const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
    // Rotation taking the cone's -Z axis to `dir`.
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 x = glm::normalize(glm::cross(up, -dir));
    const glm::vec3 y = glm::cross(-dir, x);
    const float base = radius * std::tan(light.outer_angle);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(x * base, 0.0f);
    m[1] = glm::vec4(y * base, 0.0f);
    m[2] = glm::vec4(-dir * radius, 0.0f);
    m[3] = glm::vec4(light.position, 1.0f);
    v.world = m;
    // Eye in the cone's unit space; inside (with margin) when between apex and base and within
    // the widening radius.
    const glm::vec3 local = glm::vec3(glm::inverse(m) * glm::vec4(eye, 1.0f));
    const float margin = near_margin / std::min(base, radius);
    const float depth = -local.z;
    v.camera_inside = depth > -margin && depth < 1.0f + margin &&
                      glm::length(glm::vec2(local)) < std::max(depth, 0.0f) * (1.0f / std::cos(3.14159265f / 16.0f)) + margin * 2.0f;
  } else {
    v.world = glm::scale(glm::translate(glm::mat4(1.0f), light.position), glm::vec3(radius));
    // The sphere volume's faces reach out to radius / inradius; the margin covers the near plane.
    v.camera_inside = distance < radius * 1.08f + near_margin;
  }
  v.marked = !v.camera_inside && v.angular_size >= light.min_marked_angular_size;
  return v;
}

}  // namespace halogen::render
