// See procedural.h.
#include "halogen/render/procedural.h"

#include <algorithm>

namespace halogen::render {

uint32_t add_material(SceneAsset& scene, const MaterialAsset& material) {
  scene.materials.push_back(material);
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

namespace {

// Appends one quad (two triangles) given its corner, two edge vectors and the normal.
void quad(std::vector<Vertex>& v, std::vector<uint32_t>& idx, uint32_t base, glm::vec3 origin, glm::vec3 u,
          glm::vec3 w, glm::vec3 n) {
  const float lu = glm::length(u), lw = glm::length(w);
  const glm::vec4 tangent(glm::normalize(u), glm::dot(glm::cross(n, glm::normalize(u)), glm::normalize(w)) < 0 ? -1.f : 1.f);
  const uint32_t first = static_cast<uint32_t>(v.size()) - base;
  const glm::vec3 corners[4] = {origin, origin + u, origin + u + w, origin + w};
  const glm::vec2 uvs[4] = {{0, 0}, {lu, 0}, {lu, lw}, {0, lw}};
  for (int i = 0; i < 4; ++i) v.push_back({corners[i], n, tangent, uvs[i]});
  // Counter-clockwise seen from the side `n` points to.
  if (glm::dot(glm::cross(u, w), n) > 0)
    idx.insert(idx.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
  else
    idx.insert(idx.end(), {first, first + 2, first + 1, first, first + 3, first + 2});
}

uint32_t finish_mesh(SceneAsset& scene, std::size_t first_vertex, std::size_t first_index, uint32_t material,
                     const glm::mat4& world, const char* name) {
  PrimitiveAsset p;
  p.first_index = static_cast<uint32_t>(first_index);
  p.index_count = static_cast<uint32_t>(scene.indices.size() - first_index);
  p.vertex_offset = static_cast<int32_t>(first_vertex);
  p.vertex_count = static_cast<uint32_t>(scene.vertices.size() - first_vertex);
  p.material = material;
  p.bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (std::size_t i = first_vertex; i < scene.vertices.size(); ++i) {
    p.bounds.min = glm::min(p.bounds.min, scene.vertices[i].position);
    p.bounds.max = glm::max(p.bounds.max, scene.vertices[i].position);
  }
  scene.meshes.push_back({name, {p}});
  const auto mesh = static_cast<uint32_t>(scene.meshes.size() - 1);
  scene.instances.push_back({mesh, world});
  return mesh;
}

}  // namespace

uint32_t add_box(SceneAsset& scene, const glm::vec3& h, const glm::mat4& world, uint32_t material) {
  const std::size_t first_vertex = scene.vertices.size(), first_index = scene.indices.size();
  const auto base = static_cast<uint32_t>(first_vertex);
  const glm::vec3 x(2 * h.x, 0, 0), y(0, 2 * h.y, 0), z(0, 0, 2 * h.z);
  quad(scene.vertices, scene.indices, base, {h.x, -h.y, h.z}, -z, y, {1, 0, 0});     // +X
  quad(scene.vertices, scene.indices, base, {-h.x, -h.y, -h.z}, z, y, {-1, 0, 0});   // -X
  quad(scene.vertices, scene.indices, base, {-h.x, h.y, h.z}, x, -z, {0, 1, 0});     // +Y
  quad(scene.vertices, scene.indices, base, {-h.x, -h.y, -h.z}, x, z, {0, -1, 0});   // -Y
  quad(scene.vertices, scene.indices, base, {-h.x, -h.y, h.z}, x, y, {0, 0, 1});     // +Z
  quad(scene.vertices, scene.indices, base, {h.x, -h.y, -h.z}, -x, y, {0, 0, -1});   // -Z
  return finish_mesh(scene, first_vertex, first_index, material, world, "box");
}

uint32_t add_plane(SceneAsset& scene, float size, const glm::mat4& world, uint32_t material) {
  const std::size_t first_vertex = scene.vertices.size(), first_index = scene.indices.size();
  const float s = size * 0.5f;
  quad(scene.vertices, scene.indices, static_cast<uint32_t>(first_vertex), {-s, 0, s}, {size, 0, 0}, {0, 0, -size},
       {0, 1, 0});
  return finish_mesh(scene, first_vertex, first_index, material, world, "plane");
}

}  // namespace halogen::render
