// See frame.h: the projections and views that frames are built with.
#include "halogen/render/frame.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace halogen::render {

glm::mat4 reversed_z_projection(const glm::mat4& proj) {
  glm::mat4 flip(1.0f);
  flip[2][2] = -1.0f;
  flip[3][2] = 1.0f;
  return flip * proj;
}

glm::mat4 perspective(float yfov, float aspect, float znear, float zfar) {
  // Right-handed, depth 0..1, with Y flipped for Vulkan's downward framebuffer Y.
  const float f = 1.0f / std::tan(yfov * 0.5f);
  glm::mat4 p(0.0f);
  p[0][0] = f / aspect;
  p[1][1] = -f;
  p[2][2] = zfar / (znear - zfar);
  p[2][3] = -1.0f;
  p[3][2] = znear * zfar / (znear - zfar);
  return p;
}

View make_view(const glm::mat4& camera_world, float yfov, float aspect, float znear, float zfar) {
  View v;
  v.view = glm::inverse(camera_world);
  v.proj = perspective(yfov, aspect, znear, zfar);
  v.prev_view_proj = v.proj * v.view;
  v.weapon_proj = perspective(yfov, aspect, kWeaponNear, kWeaponFar);
  v.prev_weapon_view_proj = v.weapon_proj * v.view;
  v.znear = znear;
  v.zfar = zfar;
  return v;
}

View frame_bounds(const glm::vec3& min, const glm::vec3& max, const glm::vec3& from, float yfov, float aspect) {
  const glm::vec3 centre = 0.5f * (min + max);
  const float radius = std::max(0.5f * glm::length(max - min), 1e-3f);
  const float fov = std::min(yfov, yfov * aspect);
  const float distance = radius / std::sin(0.5f * fov);
  const glm::vec3 eye = centre + glm::normalize(from) * distance;
  const glm::vec3 up = std::abs(glm::normalize(from).y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::mat4 camera_world = glm::inverse(glm::lookAt(eye, centre, up));
  return make_view(camera_world, yfov, aspect, std::max(distance - radius * 1.5f, distance * 0.01f),
                   distance + radius * 1.5f);
}

}  // namespace halogen::render
