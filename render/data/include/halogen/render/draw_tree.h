// DrawTree: the talk's "objects store a decision-tree with DrawParts". No virtual Draw(): an
// object is data (a tree of nodes), and the extraction jobs walk it for each view to emit the
// DrawParts that view needs. Node kinds:
//   parts        emit DrawParts [first, first + count) of DrawTree::parts
//   lod          pick ONE child by the object's size on screen (children finest first; child i
//                is used when the screen size >= lod_min_screen[first + i]; below the last
//                threshold nothing is drawn)
//   pass_filter  visit the children only in the passes named by `pass_mask` (e.g. a cheaper
//                proxy for shadow maps)
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/frame.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

enum DrawPass : uint32_t { kDrawPassMain = 1u << 0, kDrawPassShadow = 1u << 1 };

struct DrawPartRef {
  uint32_t primitive = 0;  // GpuScene primitive index (see primitive_offsets())
  uint32_t material = 0;
  uint32_t flags = 0;
};

enum class DrawNodeKind : uint8_t { parts, lod, pass_filter };

struct DrawNode {
  DrawNodeKind kind = DrawNodeKind::parts;
  uint32_t first = 0;
  uint32_t count = 0;
  uint32_t pass_mask = kDrawPassMain | kDrawPassShadow;
};

struct DrawTree {
  std::vector<DrawNode> nodes;           // nodes[0] is the root
  std::vector<uint32_t> children;        // node indices, for lod and pass_filter nodes
  std::vector<float> lod_min_screen;     // parallel to `children`
  std::vector<DrawPartRef> parts;
  glm::vec3 bounds_min{0.0f};            // object space, for culling and LOD
  glm::vec3 bounds_max{0.0f};
};

struct DrawContext {
  glm::vec3 eye{0.0f};
  float proj_scale_y = 1.0f;  // |proj[1][1]| = 1 / tan(fov_y / 2)
  uint32_t pass = kDrawPassMain;
  float lod_bias = 1.0f;      // > 1 keeps finer LODs longer
};

// Projected diameter of a world-space sphere as a fraction of the screen height (1 = fills it).
float screen_size(const glm::vec4& sphere, const DrawContext& ctx);

// Walks `tree` for one object and appends its DrawParts for this view and pass.
void evaluate_draw_tree(const DrawTree& tree, const glm::mat4& world, const glm::mat4& prev_world,
                        const DrawContext& ctx, std::vector<DrawPart>& out);

// Index of each mesh's first primitive in the GpuScene numbering (meshes in order, then their
// primitives), plus a final entry with the total.
std::vector<uint32_t> primitive_offsets(const SceneAsset& asset);

// Appends one DrawPart per primitive of every instance in `asset`, placed by `transform`, in the
// GpuScene numbering (shadow casters; double-sided and alpha-masked from their materials).
void append_asset_draws(const SceneAsset& asset, const glm::mat4& transform, std::vector<DrawPart>& out);

// A tree that draws every primitive of `mesh` (one parts node).
DrawTree single_mesh_tree(const SceneAsset& asset, uint32_t mesh);

// Appends simplified copies of `mesh` (meshoptimizer, one new mesh per ratio of the original
// triangle count) and returns a tree whose lod node picks the original or a copy by screen
// size: level i (0 = original) is used at screen sizes >= min_screen[i].
DrawTree make_lod_tree(SceneAsset& asset, uint32_t mesh, const std::vector<float>& ratios,
                       const std::vector<float>& min_screen);

}  // namespace halogen::render
