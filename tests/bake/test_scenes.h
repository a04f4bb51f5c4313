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
  const auto first_vertex = static_cast<uint32_t>(s.vertices.size());
  const auto first_index = static_cast<uint32_t>(s.indices.size());
  constexpr float kPi = 3.14159265358979f;
  for (uint32_t r = 0; r <= rings; ++r) {
    const float theta = kPi * float(r) / float(rings);  // from +Y down
    for (uint32_t k = 0; k <= segments; ++k) {
      const float phi = 2.0f * kPi * float(k) / float(segments);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      const glm::vec3 t(-std::sin(phi), 0.0f, -std::cos(phi));
      s.vertices.push_back({radius * n, n, glm::vec4(t, 1.0f), {float(k) / float(segments), float(r) / float(rings)}});
    }
  }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t k = 0; k < segments; ++k) {
      const uint32_t a = r * (segments + 1) + k, b = a + segments + 1;
      s.indices.insert(s.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  render::PrimitiveAsset p;
  p.first_index = first_index;
  p.index_count = static_cast<uint32_t>(s.indices.size()) - first_index;
  p.vertex_offset = static_cast<int32_t>(first_vertex);
  p.vertex_count = static_cast<uint32_t>(s.vertices.size()) - first_vertex;
  p.material = material;
  p.bounds = {glm::vec3(-radius), glm::vec3(radius)};
  s.meshes.push_back({"sphere", {p}});
  s.instances.push_back({static_cast<uint32_t>(s.meshes.size() - 1), glm::translate(glm::mat4(1.0f), centre)});
  return static_cast<uint32_t>(s.meshes.size() - 1);
}

inline render::View look_at(glm::vec3 eye, glm::vec3 target, float aspect, float yfov = 0.9f) {
  return render::make_view(glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0))), yfov, aspect, 0.1f, 60.0f);
}

}  // namespace halogen::bake::testing
