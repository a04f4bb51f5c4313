// See procedural.h.
#include "halogen/render/procedural.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace halogen::render {

uint32_t add_material(SceneAsset& scene, const MaterialAsset& material) {
  scene.materials.push_back(material);
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

namespace {

// Appends one quad (two triangles) given its corner, two edge vectors and the normal, in the
// mesh's space; `uv_origin` and `uv_scale` map the corner's (0, 0) and the edge lengths to UVs.
void quad(std::vector<Vertex>& v, std::vector<uint32_t>& idx, uint32_t base, glm::vec3 origin, glm::vec3 u,
          glm::vec3 w, glm::vec3 n, glm::vec2 uv_origin = glm::vec2(0.0f), glm::vec2 uv_scale = glm::vec2(1.0f)) {
  const float lu = glm::length(u), lw = glm::length(w);
  // glTF's frame: the bitangent cross(n, t) * w points up the image, towards decreasing v (the
  // normal map's +Y); v grows along `w`, so the bitangent points against it.
  const glm::vec4 tangent(glm::normalize(u), glm::dot(glm::cross(n, glm::normalize(u)), glm::normalize(w)) < 0 ? 1.f : -1.f);
  const uint32_t first = static_cast<uint32_t>(v.size()) - base;
  const glm::vec3 corners[4] = {origin, origin + u, origin + u + w, origin + w};
  const glm::vec2 uvs[4] = {{0, 0}, {lu, 0}, {lu, lw}, {0, lw}};
  for (int i = 0; i < 4; ++i) v.push_back({corners[i], n, tangent, uv_origin + uvs[i] * uv_scale});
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

uint32_t add_box(SceneAsset& scene, const glm::vec3& h, const glm::mat4& world, uint32_t material, const BoxUvs& uvs) {
  const std::size_t first_vertex = scene.vertices.size(), first_index = scene.indices.size();
  const auto base = static_cast<uint32_t>(first_vertex);
  const glm::vec3 x(2 * h.x, 0, 0), y(0, 2 * h.y, 0), z(0, 0, 2 * h.z);
  const float per_metre = 1.0f / uvs.tile_metres;
  auto face = [&](glm::vec3 origin, glm::vec3 u, glm::vec3 w, glm::vec3 n) {
    if (!uvs.world_aligned) return quad(scene.vertices, scene.indices, base, origin, u, w, n, glm::vec2(0.0f), glm::vec2(per_metre));
    // World metres along the face's edges as `world` places them, from the world origin.
    const glm::vec3 wu = glm::mat3(world) * u, ww = glm::mat3(world) * w, corner = glm::vec3(world * glm::vec4(origin, 1.0f));
    const glm::vec3 eu = glm::normalize(wu), ew = glm::normalize(ww);
    const glm::vec2 scale(glm::length(wu) / glm::length(u), glm::length(ww) / glm::length(w));
    quad(scene.vertices, scene.indices, base, origin, u, w, n, glm::vec2(glm::dot(corner, eu), glm::dot(corner, ew)) * per_metre,
         scale * per_metre);
  };
  face({h.x, -h.y, h.z}, -z, y, {1, 0, 0});     // +X
  face({-h.x, -h.y, -h.z}, z, y, {-1, 0, 0});   // -X
  face({-h.x, h.y, h.z}, x, -z, {0, 1, 0});     // +Y
  face({-h.x, -h.y, -h.z}, x, z, {0, -1, 0});   // -Y
  face({-h.x, -h.y, h.z}, x, y, {0, 0, 1});     // +Z
  face({h.x, -h.y, -h.z}, -x, y, {0, 0, -1});   // -Z
  return finish_mesh(scene, first_vertex, first_index, material, world, "box");
}

uint32_t add_sphere(SceneAsset& scene, float radius, uint32_t rings, uint32_t segments, const glm::mat4& world,
                    uint32_t material) {
  rings = std::max(rings, 2u);
  segments = std::max(segments, 3u);
  const std::size_t first_vertex = scene.vertices.size(), first_index = scene.indices.size();
  constexpr float kPi = 3.14159265358979f;
  // (rings + 1) x (segments + 1) vertices: the seam and the poles keep vertices of their own,
  // so every vertex has one UV.
  for (uint32_t r = 0; r <= rings; ++r) {
    const float theta = kPi * float(r) / float(rings);  // from +Y down
    for (uint32_t s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * float(s) / float(segments);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      const glm::vec3 t(-std::sin(phi), 0.0f, -std::cos(phi));  // along increasing phi
      scene.vertices.push_back({n * radius, n, glm::vec4(t, 1.0f), glm::vec2(float(s) / float(segments), float(r) / float(rings))});
    }
  }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      // Counter-clockwise seen from outside.
      scene.indices.insert(scene.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return finish_mesh(scene, first_vertex, first_index, material, world, "sphere");
}

uint32_t add_plane(SceneAsset& scene, float size, const glm::mat4& world, uint32_t material) {
  const std::size_t first_vertex = scene.vertices.size(), first_index = scene.indices.size();
  const float s = size * 0.5f;
  quad(scene.vertices, scene.indices, static_cast<uint32_t>(first_vertex), {-s, 0, s}, {size, 0, 0}, {0, 0, -size},
       {0, 1, 0});
  return finish_mesh(scene, first_vertex, first_index, material, world, "plane");
}

LightGrid make_light_grid(uint32_t lights, float aspect, uint32_t floor_tiles) {
  constexpr float kSize = 24.0f;
  constexpr int kCells = 8;  // pillars on every other cell of an 8 x 8 grid
  constexpr float kCell = kSize / kCells;
  floor_tiles = std::clamp(floor_tiles, 1u, 64u);
  const float tile_size = kSize / float(floor_tiles);
  LightGrid g;
  MaterialAsset floor;
  floor.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  floor.roughness = 0.7f;
  MaterialAsset stone = floor;
  stone.base_color = glm::vec4(0.55f, 0.5f, 0.45f, 1.0f);
  stone.roughness = 0.5f;
  const uint32_t floor_material = add_material(g.asset, floor);
  const uint32_t stone_material = add_material(g.asset, stone);
  const uint32_t tile = add_plane(g.asset, tile_size, glm::mat4(1.0f), floor_material);
  g.asset.instances.clear();
  for (uint32_t z = 0; z < floor_tiles; ++z)
    for (uint32_t x = 0; x < floor_tiles; ++x) {
      InstanceAsset floor_tile;
      floor_tile.mesh = tile;
      floor_tile.world = glm::translate(glm::mat4(1.0f), {-0.5f * kSize + (float(x) + 0.5f) * tile_size, 0.0f,
                                                          -0.5f * kSize + (float(z) + 0.5f) * tile_size});
      g.asset.instances.push_back(floor_tile);
    }
  uint32_t pillar = UINT32_MAX;
  for (int z = 0; z < kCells; ++z)
    for (int x = 0; x < kCells; ++x) {
      if ((x + z) % 2) continue;
      const glm::vec3 centre(-0.5f * kSize + (float(x) + 0.5f) * kCell, 0.0f, -0.5f * kSize + (float(z) + 0.5f) * kCell);
      const glm::mat4 at = glm::translate(glm::mat4(1.0f), centre + glm::vec3(0.7f, 1.0f, 0.7f));
      if (pillar == UINT32_MAX) {
        pillar = add_box(g.asset, glm::vec3(0.25f, 1.0f, 0.25f), at, stone_material);
      } else {
        InstanceAsset p;
        p.mesh = pillar;
        p.world = at;
        g.asset.instances.push_back(p);
      }
    }
  g.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0.0f, 15.0f, 19.0f), glm::vec3(0.0f, 0.0f, -1.5f), glm::vec3(0, 1, 0))),
                     0.9f, aspect, 0.5f, 80.0f);
  const auto side = static_cast<uint32_t>(std::ceil(std::sqrt(double(std::max(lights, 1u)))));
  const float spacing = kSize / float(side);
  // The lights reaching a floor point grow as 1 / spacing^2: dim each to keep the sum level.
  const float intensity = std::clamp(spacing * spacing / (0.5f * kLightGridRadius * kLightGridRadius), 0.05f, 1.5f);
  for (uint32_t z = 0; z < side; ++z)
    for (uint32_t x = 0; x < side; ++x) {
      LocalLight l;
      const float u = side > 1 ? float(x) / float(side - 1) : 0.5f, v = side > 1 ? float(z) / float(side - 1) : 0.5f;
      l.position = {-0.5f * kSize + (float(x) + 0.5f) * spacing, 0.5f, -0.5f * kSize + (float(z) + 0.5f) * spacing};
      l.radius = kLightGridRadius;
      l.color = {0.3f + 0.7f * u, 0.3f + 0.7f * v, 1.0f - 0.6f * u};
      l.intensity = intensity;
      g.lights.push_back(l);
    }
  return g;
}

}  // namespace halogen::render
