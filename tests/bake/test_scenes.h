// Scenes the bake suites share: a floor, a UV sphere (the analytic shadow's occluder), matte
// materials, a camera framing them. Made in code so each test knows the exact geometry.
#pragma once

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/procedural.h"
#include "halogen/render/scene_asset.h"

namespace halogen::bake::testing {

inline render::MaterialAsset matte(glm::vec3 color, float roughness = 0.7f, float metallic = 0.0f) {
  render::MaterialAsset m;
  m.base_color = glm::vec4(color, 1.0f);
  m.metallic = metallic;
  m.roughness = roughness;
  return m;
}

// A UV sphere of `segments` around and `rings` from pole to pole, outward-facing and
// counter-clockwise seen from outside. Every vertex lies on the true sphere, so the mesh lies
// inside it, by under radius * (1 - cos(pi / segments) * cos(pi / rings)) (0.3 % at 64 x 32);
// the rings' first and last triangles are degenerate (two vertices at the pole). One instance
// at `centre`.
inline uint32_t add_uv_sphere(render::SceneAsset& s, float radius, glm::vec3 centre, uint32_t material,
                              uint32_t segments = 64, uint32_t rings = 32) {
  return render::add_sphere(s, radius, rings, segments, glm::translate(glm::mat4(1.0f), centre), material);
}

inline render::View look_at(glm::vec3 eye, glm::vec3 target, float aspect, float yfov = 0.9f) {
  return render::make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), yfov, aspect, 0.1f, 60.0f);
}

}  // namespace halogen::bake::testing
