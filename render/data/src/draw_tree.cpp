// See draw_tree.h.
#include "halogen/render/draw_tree.h"

#include <algorithm>
#include <cmath>

#include <meshoptimizer.h>

#include "halogen/render/culling.h"
#include "halogen/render/error.h"

namespace halogen::render {

float screen_size(const glm::vec4& sphere, const DrawContext& ctx) {
  const float d = glm::length(glm::vec3(sphere) - ctx.eye);
  if (d <= sphere.w) return 1e9f;  // the eye is inside the bounds
  return sphere.w * ctx.proj_scale_y / d;  // diameter / screen height = r * cot(fov/2) / d
}

void evaluate_draw_tree(const DrawTree& tree, const glm::mat4& world, const glm::mat4& prev_world,
                        const DrawContext& ctx, std::vector<DrawPart>& out) {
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
        for (uint32_t c = node.first; c < node.first + node.count; ++c) {
          if (size >= tree.lod_min_screen[c]) {
            if (depth < 32) stack[depth++] = tree.children[c];
            break;
          }
        }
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

void append_asset_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out) {
  const std::vector<uint32_t> first = primitive_offsets(asset);
  for (const InstanceAsset& inst : asset.instances) {
    const glm::mat4 world = transform * inst.world;
    const MeshAsset& mesh = asset.meshes.at(inst.mesh);
    for (uint32_t i = 0; i < mesh.primitives.size(); ++i) {
      DrawPart part;
      part.primitive = first[inst.mesh] + i;
      part.material = mesh.primitives[i].material;
      part.flags = kDrawShadowCaster;
      if (asset.materials[part.material].double_sided) part.flags |= kDrawDoubleSided;
      if (asset.materials[part.material].alpha_mask) part.flags |= kDrawAlphaMask;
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
    uint32_t flags = kDrawShadowCaster;
    if (mat.double_sided) flags |= kDrawDoubleSided;
    if (mat.alpha_mask) flags |= kDrawAlphaMask;
    tree.parts.push_back({offsets[mesh] + p, m.primitives[p].material, flags});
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
      // meshoptimizer works on the primitive's own vertex range.
      const Vertex* verts = asset.vertices.data() + p.vertex_offset;
      uint32_t max_index = 0;
      for (uint32_t i = 0; i < p.index_count; ++i) max_index = std::max(max_index, asset.indices[p.first_index + i]);
      const std::size_t vertex_count = p.index_count ? max_index + 1 : 0;
      std::vector<uint32_t> simplified(p.index_count);
      const std::size_t target = std::max<std::size_t>(3, std::size_t(float(p.index_count) * ratio) / 3 * 3);
      const std::size_t n = meshopt_simplify(simplified.data(), asset.indices.data() + p.first_index, p.index_count,
                                             &verts->position.x, vertex_count, sizeof(Vertex), target, 0.05f, 0, nullptr);
      PrimitiveAsset q = p;
      q.first_index = static_cast<uint32_t>(asset.indices.size());
      q.index_count = static_cast<uint32_t>(n);
      asset.indices.insert(asset.indices.end(), simplified.begin(), simplified.begin() + static_cast<std::ptrdiff_t>(n));
      lod.primitives.push_back(q);
    }
    asset.meshes.push_back(std::move(lod));
    levels.push_back(static_cast<uint32_t>(asset.meshes.size() - 1));
  }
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

}  // namespace halogen::render
