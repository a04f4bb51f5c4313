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
  // > 0: an orthographic view (a sun cascade) this many world units across; sizes are then
  // fractions of that extent, whatever the distance.
  float ortho_extent = 0.0f;
  uint32_t pass = kDrawPassMain;
  // Screen sizes are multiplied by this before the LOD thresholds: > 1 keeps finer LODs longer.
  // build_lod_tree's thresholds are for a kLodReferenceHeight-pixel view, so a view H pixels
  // high (or a shadow map H texels across) sets H / kLodReferenceHeight.
  float lod_bias = 1.0f;
  // With a memory of the last pick (evaluate_draw_tree's `lod_memory`), that level is kept while
  // the size stays within this fraction beyond its thresholds, so an object hovering at a
  // threshold does not flip between levels every frame.
  float lod_hysteresis = 0.1f;
};

// Projected diameter of a world-space sphere as a fraction of the screen height (1 = fills it);
// for an orthographic context, of its extent.
float screen_size(const glm::vec4& sphere, const DrawContext& ctx);

// Walks `tree` for one object and appends its DrawParts for this view and pass. `lod_memory`
// (optional, one byte per object and view, 0 before the first frame) holds the level the first
// lod node picked last time, and is updated: the pick then has hysteresis.
void evaluate_draw_tree(const DrawTree& tree, const glm::mat4& world, const glm::mat4& prev_world,
                        const DrawContext& ctx, std::vector<DrawPart>& out, uint8_t* lod_memory = nullptr);

// Index of each mesh's first primitive in the GpuScene numbering (meshes in order, then their
// primitives), plus a final entry with the total.
std::vector<uint32_t> primitive_offsets(const SceneAsset& asset);
// Each primitive's object-space bounds, in the same numbering (DrawPart::primitive).
std::vector<Bounds> primitive_bounds(const SceneAsset& asset);

// A part's DrawFlags from its material: double-sided, alpha-masked, and either a shadow caster
// (opaque) or transparent (alpha-blended: the forward pass, no shadow).
uint32_t material_draw_flags(const MaterialAsset& material);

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

// The view height build_lod_tree's thresholds are computed for (DrawContext::lod_bias).
constexpr float kLodReferenceHeight = 720.0f;

struct LodSettings {
  // A level is drawn only where its simplification error (meshoptimizer's, the largest distance
  // a surface moved, in object space) projects to at most this many pixels of a
  // kLodReferenceHeight-pixel view. The error counts positions only, not how normals and texture
  // coordinates stretch over the larger triangles, so it is set well below a pixel: measured on
  // the FlightHelmet filling a 640x360 view (docs/BENCHMARKS.md "LODs"), 1 pixel changed the
  // image by a mean FLIP of 0.015, 1/8 pixel by 0.0014.
  float pixel_error = 0.125f;
  float ratio = 0.5f;             // each level aims at this share of the previous level's triangles
  uint32_t min_triangles = 2000;  // meshes below this get no LODs; levels stop above it
  uint32_t max_levels = 5;        // the original included
  // A level is kept only if its relative error (over the mesh's extent) is at most this: past it
  // meshoptimizer has started to destroy the shape rather than simplify it.
  float max_relative_error = 0.05f;
};

// What build_lod_tree made: per level (0 = the original) its triangles, its error (object
// space) and the screen size from which it is drawn.
struct LodLevel {
  uint32_t triangles = 0;
  float error = 0.0f;
  float min_screen = 0.0f;
};

// LOD levels of `mesh` from meshoptimizer (each primitive simplified from the original, seams and
// the primitive's borders kept), appended to `asset` as new meshes, and a tree whose lod node
// picks a level by screen size: the thresholds follow from each level's error and
// `settings.pixel_error`, so no level is drawn where it would move a surface by more than that.
// A mesh that is too small or does not simplify gets the single-level tree. `levels` (optional)
// receives the levels made.
DrawTree build_lod_tree(SceneAsset& asset, uint32_t mesh, const LodSettings& settings = {},
                        std::vector<LodLevel>* levels = nullptr);

}  // namespace halogen::render
