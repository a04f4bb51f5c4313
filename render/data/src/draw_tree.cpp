// See draw_tree.h.
#include "halogen/render/draw_tree.h"

#include <algorithm>
#include <cmath>

#include <meshoptimizer.h>

#include "halogen/render/culling.h"
#include "halogen/render/error.h"

namespace halogen::render {

float screen_size(const glm::vec4& sphere, const DrawContext& ctx) {
  if (ctx.ortho_extent > 0.0f) return 2.0f * sphere.w / ctx.ortho_extent;
  const float d = glm::length(glm::vec3(sphere) - ctx.eye);
  if (d <= sphere.w) return 1e9f;  // the eye is inside the bounds
  return sphere.w * ctx.proj_scale_y / d;  // diameter / screen height = r * cot(fov/2) / d
}

void evaluate_draw_tree(const DrawTree& tree, const glm::mat4& world, const glm::mat4& prev_world,
                        const DrawContext& ctx, std::vector<DrawPart>& out, uint8_t* lod_memory) {
  if (tree.nodes.empty()) return;
  float size = -1.0f;  // computed on the first lod node
  uint32_t stack[32];
  uint32_t depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const DrawNode& node = tree.nodes[stack[--depth]];
    switch (node.kind) {
      case DrawNodeKind::parts:
        for (uint32_t i = node.first; i < node.first + node.count; ++i) {
          const DrawPartRef& p = tree.parts[i];
          out.push_back({p.primitive, p.material, p.flags, world, prev_world});
        }
        break;
      case DrawNodeKind::lod: {
        if (size < 0.0f) size = screen_size(bounding_sphere(tree.bounds_min, tree.bounds_max, world), ctx) * ctx.lod_bias;
        uint32_t pick = node.count;  // none: smaller than the last threshold
        for (uint32_t c = 0; c < node.count; ++c) {
          if (size >= tree.lod_min_screen[node.first + c]) {
            pick = c;
            break;
          }
        }
        if (lod_memory) {
          // Last frame's level stays while the size is within the hysteresis band around its
          // own range [min_screen[prev], min_screen[prev - 1]).
          const uint32_t prev = uint32_t(*lod_memory) - 1u;
          if (*lod_memory != 0 && prev < node.count) {
            const float lo = tree.lod_min_screen[node.first + prev] * (1.0f - ctx.lod_hysteresis);
            const float hi = prev == 0 ? INFINITY : tree.lod_min_screen[node.first + prev - 1] * (1.0f + ctx.lod_hysteresis);
            if (size >= lo && size < hi) pick = prev;
          }
          *lod_memory = pick < node.count && pick < 255 ? uint8_t(pick + 1) : 0;
          lod_memory = nullptr;  // the first lod node's pick only
        }
        if (pick < node.count && depth < 32) stack[depth++] = tree.children[node.first + pick];
        break;
      }
      case DrawNodeKind::pass_filter:
        if (node.pass_mask & ctx.pass)
          for (uint32_t c = node.first; c < node.first + node.count && depth < 32; ++c) stack[depth++] = tree.children[c];
        break;
    }
  }
}

std::vector<uint32_t> primitive_offsets(const SceneAsset& asset) {
  std::vector<uint32_t> offsets;
  uint32_t n = 0;
  for (const MeshAsset& m : asset.meshes) {
    offsets.push_back(n);
    n += static_cast<uint32_t>(m.primitives.size());
  }
  offsets.push_back(n);
  return offsets;
}

std::vector<Bounds> primitive_bounds(const SceneAsset& asset) {
  std::vector<Bounds> out;
  for (const MeshAsset& m : asset.meshes)
    for (const PrimitiveAsset& p : m.primitives) out.push_back(p.bounds);
  return out;
}

uint32_t material_draw_flags(const MaterialAsset& material) {
  uint32_t flags = material.alpha_blend ? kDrawTransparent : kDrawShadowCaster;
  if (material.double_sided) flags |= kDrawDoubleSided;
  if (material.alpha_mask) flags |= kDrawAlphaMask;
  return flags;
}

void append_asset_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out) {
  const std::vector<uint32_t> first = primitive_offsets(asset);
  for (const InstanceAsset& inst : asset.instances) {
    const glm::mat4 world = transform * inst.world;
    const MeshAsset& mesh = asset.meshes.at(inst.mesh);
    for (uint32_t i = 0; i < mesh.primitives.size(); ++i) {
      DrawPart part;
      part.primitive = first[inst.mesh] + i;
      part.material = mesh.primitives[i].material;
      part.flags = material_draw_flags(asset.materials[part.material]);
      part.world = world;
      part.prev_world = world;
      out.push_back(part);
    }
  }
}

namespace {

void append_parts_node(const SceneAsset& asset, uint32_t mesh, const std::vector<uint32_t>& offsets, DrawTree& tree) {
  DrawNode node;
  node.kind = DrawNodeKind::parts;
  node.first = static_cast<uint32_t>(tree.parts.size());
  const MeshAsset& m = asset.meshes.at(mesh);
  for (uint32_t p = 0; p < m.primitives.size(); ++p) {
    const MaterialAsset& mat = asset.materials.at(m.primitives[p].material);
    tree.parts.push_back({offsets[mesh] + p, m.primitives[p].material, material_draw_flags(mat)});
  }
  node.count = static_cast<uint32_t>(tree.parts.size()) - node.first;
  tree.nodes.push_back(node);
}

void set_bounds(const SceneAsset& asset, uint32_t mesh, DrawTree& tree) {
  Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (const PrimitiveAsset& p : asset.meshes.at(mesh).primitives) {
    b.min = glm::min(b.min, p.bounds.min);
    b.max = glm::max(b.max, p.bounds.max);
  }
  if (b.min.x > b.max.x) b = Bounds{};
  tree.bounds_min = b.min;
  tree.bounds_max = b.max;
}

}  // namespace

DrawTree single_mesh_tree(const SceneAsset& asset, uint32_t mesh) {
  DrawTree tree;
  append_parts_node(asset, mesh, primitive_offsets(asset), tree);
  set_bounds(asset, mesh, tree);
  return tree;
}

namespace {

// A copy of `p` whose indices are meshoptimizer's simplification of its own, aiming at
// `target_index_count` without moving any surface by more than `max_relative_error` of the
// primitive's extent; `abs_error` receives the error reached, in object space.
PrimitiveAsset simplify_primitive(SceneAsset& asset, const PrimitiveAsset& p, std::size_t target_index_count,
                                  float max_relative_error, float& abs_error) {
  // meshoptimizer works on the primitive's own vertex range.
  const Vertex* verts = asset.vertices.data() + p.vertex_offset;
  uint32_t max_index = 0;
  for (uint32_t i = 0; i < p.index_count; ++i) max_index = std::max(max_index, asset.indices[p.first_index + i]);
  const std::size_t vertex_count = p.index_count ? max_index + 1 : 0;
  std::vector<uint32_t> simplified(p.index_count);
  float relative = 0.0f;
  const std::size_t n = meshopt_simplify(simplified.data(), asset.indices.data() + p.first_index, p.index_count,
                                         &verts->position.x, vertex_count, sizeof(Vertex), target_index_count,
                                         max_relative_error, 0, &relative);
  abs_error = vertex_count ? relative * meshopt_simplifyScale(&verts->position.x, vertex_count, sizeof(Vertex)) : 0.0f;
  PrimitiveAsset q = p;
  q.first_index = static_cast<uint32_t>(asset.indices.size());
  q.index_count = static_cast<uint32_t>(n);
  asset.indices.insert(asset.indices.end(), simplified.begin(), simplified.begin() + static_cast<std::ptrdiff_t>(n));
  return q;
}

// The tree over `levels` (meshes, finest first), level i drawn from screen size min_screen[i].
DrawTree lod_tree(const SceneAsset& asset, uint32_t mesh, const std::vector<uint32_t>& levels,
                  const std::vector<float>& min_screen) {
  const std::vector<uint32_t> offsets = primitive_offsets(asset);
  DrawTree tree;
  tree.nodes.push_back({DrawNodeKind::lod, 0, static_cast<uint32_t>(levels.size()), kDrawPassMain | kDrawPassShadow});
  for (std::size_t i = 0; i < levels.size(); ++i) {
    tree.children.push_back(static_cast<uint32_t>(tree.nodes.size()));
    tree.lod_min_screen.push_back(min_screen[i]);
    append_parts_node(asset, levels[i], offsets, tree);
  }
  set_bounds(asset, mesh, tree);
  return tree;
}

uint32_t triangle_count(const MeshAsset& mesh) {
  uint32_t n = 0;
  for (const PrimitiveAsset& p : mesh.primitives) n += p.index_count / 3;
  return n;
}

}  // namespace

DrawTree make_lod_tree(SceneAsset& asset, uint32_t mesh, const std::vector<float>& ratios,
                       const std::vector<float>& min_screen) {
  if (min_screen.size() != ratios.size() + 1)
    throw Error("make_lod_tree: one screen-size threshold per level (original + " + std::to_string(ratios.size()) +
                ") is required");
  std::vector<uint32_t> levels = {mesh};
  for (float ratio : ratios) {
    MeshAsset lod;
    lod.name = asset.meshes.at(mesh).name + ".lod" + std::to_string(levels.size());
    for (const PrimitiveAsset& p : asset.meshes.at(mesh).primitives) {
      const std::size_t target = std::max<std::size_t>(3, std::size_t(float(p.index_count) * ratio) / 3 * 3);
      float error = 0.0f;
      lod.primitives.push_back(simplify_primitive(asset, p, target, 0.05f, error));
    }
    asset.meshes.push_back(std::move(lod));
    levels.push_back(static_cast<uint32_t>(asset.meshes.size() - 1));
  }
  return lod_tree(asset, mesh, levels, min_screen);
}

DrawTree build_lod_tree(SceneAsset& asset, uint32_t mesh, const LodSettings& settings, std::vector<LodLevel>* report) {
  for (const PrimitiveAsset& p : asset.meshes.at(mesh).primitives) {
    if (p.skin_first < 0) continue;
    // A skinned mesh's DrawParts are pointed at its own primitives' skinned vertices
    // (gameplay's use_skinned_vertices): a LOD mesh would need the same mapping. Not yet.
    if (report) *report = {{triangle_count(asset.meshes[mesh]), 0.0f, 0.0f}};
    return single_mesh_tree(asset, mesh);
  }
  std::vector<uint32_t> levels = {mesh};
  std::vector<LodLevel> made = {{triangle_count(asset.meshes.at(mesh)), 0.0f, 0.0f}};
  const float ratio = std::clamp(settings.ratio, 0.05f, 0.95f);
  float share = 1.0f;
  while (levels.size() < settings.max_levels && made.back().triangles >= settings.min_triangles) {
    share *= ratio;
    MeshAsset lod;
    lod.name = asset.meshes.at(mesh).name + ".lod" + std::to_string(levels.size());
    LodLevel level{0, made.back().error, 0.0f};  // errors never decrease from level to level
    for (const PrimitiveAsset& p : asset.meshes.at(mesh).primitives) {
      const std::size_t target = std::max<std::size_t>(3, std::size_t(float(p.index_count) * share) / 3 * 3);
      float error = 0.0f;
      lod.primitives.push_back(simplify_primitive(asset, p, target, settings.max_relative_error, error));
      level.triangles += lod.primitives.back().index_count / 3;
      level.error = std::max(level.error, error);
    }
    // Stop where meshoptimizer no longer gets near the aim (the error bound holds it back): a
    // level barely smaller than the last costs a threshold and memory for nothing. Its indices
    // stay in the asset's index array, unreferenced.
    if (float(level.triangles) > 0.85f * float(made.back().triangles)) break;
    asset.meshes.push_back(std::move(lod));
    levels.push_back(static_cast<uint32_t>(asset.meshes.size() - 1));
    made.push_back(level);
  }
  // Level i is drawn while level i + 1 would move a surface by more than pixel_error pixels:
  // an error e (object space) on an object of bounding radius r covering a share s of a view H
  // pixels high spans e * s * H / (2 r) pixels, so level i + 1 is good below
  // s = 2 r pixel_error / (e H).
  DrawTree bounds;
  set_bounds(asset, mesh, bounds);
  const float radius = 0.5f * glm::length(bounds.bounds_max - bounds.bounds_min);
  std::vector<float> min_screen(levels.size(), 0.0f);
  for (std::size_t i = 0; i + 1 < levels.size(); ++i) {
    const float e = std::max(made[i + 1].error, 1e-6f * radius);
    min_screen[i] = 2.0f * radius * settings.pixel_error / (e * kLodReferenceHeight);
    made[i].min_screen = min_screen[i];
  }
  if (report) *report = made;
  return lod_tree(asset, mesh, levels, min_screen);
}

}  // namespace halogen::render
