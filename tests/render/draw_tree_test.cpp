// Culling kernels and DrawTree evaluation (LOD by screen size, pass filters).
#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/culling.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::render {
namespace {

View test_view() {
  return make_view(glm::inverse(glm::lookAt(glm::vec3(0, 0, 0), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0))), 1.0f,
                   16.0f / 9.0f, 0.1f, 100.0f);
}

TEST(Culling, SpheresOutsideTheFrustumAreCulledAndStraddlingOnesKept) {
  const View v = test_view();
  const Frustum f = frustum_from(v.proj * v.view);
  const std::vector<glm::vec4> spheres = {
      {0, 0, -10, 1},     // in front
      {0, 0, 10, 1},      // behind the camera
      {-50, 0, -10, 1},   // far left
      {50, 0, -10, 1},    // far right
      {0, 50, -10, 1},    // above
      {0, -50, -10, 1},   // below
      {0, 0, -150, 1},    // beyond the far plane
      {0, 0, -100.5f, 1}, // straddles the far plane
      {0, 0, 0.5f, 1},    // contains the eye
  };
  std::vector<uint8_t> visible(spheres.size());
  cull_spheres(spheres, f, visible);
  EXPECT_EQ(visible, (std::vector<uint8_t>{1, 0, 0, 0, 0, 0, 0, 1, 1}));
}

// Nearest first by the distance to each part's bounds: a floor around the camera first, then
// a near box, a far wall; equal keys in list order; a part with no bounds last.
TEST(Culling, FrontToBackOrderDrawsTheNearestBoundsFirstAndKeepsTiesInOrder) {
  const std::vector<Bounds> bounds = {{glm::vec3(-0.5f), glm::vec3(0.5f)}, {glm::vec3(-20, -0.1f, -20), glm::vec3(20, 0, 20)}};
  auto part = [](uint32_t primitive, glm::vec3 at) {
    DrawPart p;
    p.primitive = primitive;
    p.world = glm::translate(glm::mat4(1.0f), at);
    return p;
  };
  // The camera at (0, 1.6, 0) looking down -z.
  const glm::mat4 view = glm::lookAt(glm::vec3(0, 1.6f, 0), glm::vec3(0, 1.6f, -1), glm::vec3(0, 1, 0));
  const std::vector<DrawPart> parts = {part(0, {0, 1, -30}),  // a far box
                                       part(7, {0, 1, -2}),   // no bounds for primitive 7
                                       part(0, {3, 1, -4}),   // a near box
                                       part(1, {0, 1.65f, 0}),  // a floor slab the camera is inside
                                       part(0, {-3, 1, -4})};  // the near box's mirror: the same key
  std::vector<std::pair<float, uint32_t>> order;
  front_to_back_order(parts, view, bounds, order);
  ASSERT_EQ(order.size(), parts.size());
  std::vector<uint32_t> got;
  for (const auto& [key, index] : order) got.push_back(index);
  EXPECT_EQ(got, (std::vector<uint32_t>{3, 2, 4, 0, 1}));
  EXPECT_EQ(order[0].first, 0.0f);
  EXPECT_EQ(order[1].first, order[2].first);
  EXPECT_TRUE(std::isinf(order[4].first));
}

TEST(DrawTree, LodNodePicksCoarserLevelsAsTheObjectShrinksOnScreen) {
  SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  uint32_t mesh = 0;  // the mesh with the most triangles
  for (uint32_t m = 0; m < asset.meshes.size(); ++m)
    if (asset.meshes[m].primitives[0].index_count > asset.meshes[mesh].primitives[0].index_count) mesh = m;
  const DrawTree tree = make_lod_tree(asset, mesh, {0.25f, 0.05f}, {0.5f, 0.1f, 0.02f});
  auto triangles_at = [&](float distance) {
    DrawContext ctx;
    ctx.eye = glm::vec3(0.0f, 0.0f, distance);
    ctx.proj_scale_y = 1.0f / std::tan(0.4f);
    std::vector<DrawPart> parts;
    evaluate_draw_tree(tree, glm::mat4(1.0f), glm::mat4(1.0f), ctx, parts);
    uint32_t tris = 0;
    const std::vector<uint32_t> offsets = primitive_offsets(asset);
    for (const DrawPart& p : parts)
      for (uint32_t m = 0; m + 1 < offsets.size(); ++m)
        if (p.primitive >= offsets[m] && p.primitive < offsets[m + 1])
          tris += asset.meshes[m].primitives[p.primitive - offsets[m]].index_count / 3;
    return tris;
  };
  const uint32_t full = asset.meshes[mesh].primitives[0].index_count / 3;
  EXPECT_EQ(triangles_at(0.5f), full);
  const uint32_t mid = triangles_at(4.0f), far = triangles_at(15.0f);
  EXPECT_LT(mid, full / 2);
  EXPECT_GT(mid, 0u);
  EXPECT_LT(far, mid);
  EXPECT_GT(far, 0u);
  EXPECT_EQ(triangles_at(500.0f), 0u);  // below the last threshold: not drawn at all
}

// The FlightHelmet's mesh with the most triangles, loaded once.
SceneAsset helmet(uint32_t& mesh) {
  SceneAsset asset = load_gltf(render::asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  mesh = 0;
  for (uint32_t m = 0; m < asset.meshes.size(); ++m)
    if (asset.meshes[m].primitives[0].index_count > asset.meshes[mesh].primitives[0].index_count) mesh = m;
  return asset;
}

uint32_t triangles_of(const SceneAsset& asset, const std::vector<DrawPart>& parts) {
  const std::vector<uint32_t> offsets = primitive_offsets(asset);
  uint32_t tris = 0;
  for (const DrawPart& p : parts)
    for (uint32_t m = 0; m + 1 < offsets.size(); ++m)
      if (p.primitive >= offsets[m] && p.primitive < offsets[m + 1])
        tris += asset.meshes[m].primitives[p.primitive - offsets[m]].index_count / 3;
  return tris;
}

TEST(BuildLodTree, LevelsHalveTheTrianglesAndTheirThresholdsFollowFromTheirErrors) {
  uint32_t mesh = 0;
  SceneAsset asset = helmet(mesh);
  std::vector<LodLevel> levels;
  const LodSettings settings;
  const DrawTree tree = build_lod_tree(asset, mesh, settings, &levels);
  ASSERT_GE(levels.size(), 3u);
  ASSERT_EQ(tree.lod_min_screen.size(), levels.size());
  const float radius = 0.5f * glm::length(tree.bounds_max - tree.bounds_min);
  for (std::size_t i = 1; i < levels.size(); ++i) {
    EXPECT_LE(float(levels[i].triangles), 0.85f * float(levels[i - 1].triangles)) << "level " << i;
    EXPECT_GE(levels[i].error, levels[i - 1].error) << "level " << i;
    EXPECT_GT(levels[i].error, 0.0f) << "level " << i;
    // Drawn from min_screen[i - 1] down: there its error spans pixel_error pixels of the view.
    const float pixels = levels[i].error * levels[i - 1].min_screen * kLodReferenceHeight / (2.0f * radius);
    EXPECT_NEAR(pixels, settings.pixel_error, 1e-3f) << "level " << i;
    EXPECT_LT(tree.lod_min_screen[i], tree.lod_min_screen[i - 1]) << "level " << i;
  }
  EXPECT_EQ(tree.lod_min_screen.back(), 0.0f);  // the coarsest level is drawn at any size
}

TEST(BuildLodTree, NoDrawnLevelMovesASurfaceByMoreThanThePixelErrorAtAnyDistance) {
  uint32_t mesh = 0;
  SceneAsset asset = helmet(mesh);
  std::vector<LodLevel> levels;
  const DrawTree tree = build_lod_tree(asset, mesh, {}, &levels);
  const float proj_scale_y = 1.0f / std::tan(0.5f);
  uint32_t last = UINT32_MAX, coarser_seen = 0;
  for (float d = 0.5f; d < 200.0f; d *= 1.1f) {
    DrawContext ctx;
    ctx.eye = glm::vec3(0.0f, 0.0f, d) + 0.5f * (tree.bounds_min + tree.bounds_max);
    ctx.proj_scale_y = proj_scale_y;
    std::vector<DrawPart> parts;
    evaluate_draw_tree(tree, glm::mat4(1.0f), glm::mat4(1.0f), ctx, parts);
    const uint32_t tris = triangles_of(asset, parts);
    EXPECT_LE(tris, last) << "farther, never more triangles (d = " << d << ")";
    last = tris;
    const auto level = std::find_if(levels.begin(), levels.end(), [&](const LodLevel& l) { return l.triangles == tris; });
    ASSERT_NE(level, levels.end()) << "d = " << d;
    // The error's projection on a kLodReferenceHeight-pixel view, from the geometry alone.
    const float pixels = level->error * proj_scale_y * kLodReferenceHeight / (2.0f * d);
    EXPECT_LE(pixels, LodSettings{}.pixel_error * 1.001f) << "d = " << d;
    coarser_seen += level != levels.begin() ? 1 : 0;
  }
  EXPECT_EQ(last, levels.back().triangles);  // far away: the coarsest
  EXPECT_GT(coarser_seen, 0u);
}

TEST(BuildLodTree, HysteresisKeepsALevelNearItsThresholdAndLetsGoBeyondTheBand) {
  uint32_t mesh = 0;
  SceneAsset asset = helmet(mesh);
  std::vector<LodLevel> levels;
  const DrawTree tree = build_lod_tree(asset, mesh, {}, &levels);
  ASSERT_GE(tree.lod_min_screen.size(), 3u);
  // Level 1 spans [min_screen[1], min_screen[0]): wide enough for the band to be tested inside it.
  ASSERT_LT(tree.lod_min_screen[1], 0.8f * tree.lod_min_screen[0]);
  const glm::vec3 centre = 0.5f * (tree.bounds_min + tree.bounds_max);
  const float radius = 0.5f * glm::length(tree.bounds_max - tree.bounds_min);
  const float t = tree.lod_min_screen[0];  // level 0 above it, level 1 below
  DrawContext ctx;
  ctx.proj_scale_y = 100.0f * t;  // a narrow view: the eye stays outside the bounds
  // The distance at which the object's screen size is `size` (screen_size = r * scale / d).
  auto pick_at = [&](float size, uint8_t* memory) {
    ctx.eye = centre + glm::vec3(0.0f, 0.0f, radius * ctx.proj_scale_y / size);
    std::vector<DrawPart> parts;
    evaluate_draw_tree(tree, glm::mat4(1.0f), glm::mat4(1.0f), ctx, parts, memory);
    return triangles_of(asset, parts);
  };
  const uint32_t fine = levels[0].triangles, coarse = levels[1].triangles;
  EXPECT_EQ(pick_at(1.05f * t, nullptr), fine);
  EXPECT_EQ(pick_at(0.95f * t, nullptr), coarse) << "without a memory: no hysteresis";
  uint8_t memory = 0;
  EXPECT_EQ(pick_at(1.05f * t, &memory), fine);
  EXPECT_EQ(memory, 1);
  EXPECT_EQ(pick_at(0.95f * t, &memory), fine) << "inside the band: kept";
  EXPECT_EQ(pick_at(0.85f * t, &memory), coarse) << "beyond the band: let go";
  EXPECT_EQ(memory, 2);
  EXPECT_EQ(pick_at(1.05f * t, &memory), coarse) << "inside the band from below: kept";
  EXPECT_EQ(pick_at(1.15f * t, &memory), fine);
}

TEST(BuildLodTree, SmallAndSkinnedMeshesGetOneLevel) {
  SceneAsset boxes;
  const uint32_t box = add_box(boxes, glm::vec3(1.0f), glm::mat4(1.0f), add_material(boxes, MaterialAsset{}));
  std::vector<LodLevel> levels;
  EXPECT_EQ(build_lod_tree(boxes, box, {}, &levels).nodes.size(), 2u);  // the lod node and one level
  EXPECT_EQ(levels.size(), 1u);
  SceneAsset fox = load_gltf(render::asset_path("gltf/Fox/Fox.glb"));
  LodSettings any_size;
  any_size.min_triangles = 1;
  const std::size_t meshes = fox.meshes.size();
  build_lod_tree(fox, 0, any_size, &levels);
  EXPECT_EQ(levels.size(), 1u);
  EXPECT_EQ(fox.meshes.size(), meshes);
}

TEST(DrawTree, AnOrthographicViewSizesObjectsByItsExtentWhateverTheDistance) {
  DrawContext ctx;
  ctx.ortho_extent = 20.0f;
  ctx.eye = glm::vec3(0.0f, 0.0f, 5.0f);
  const float near_size = screen_size(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), ctx);
  ctx.eye = glm::vec3(0.0f, 0.0f, 500.0f);
  EXPECT_FLOAT_EQ(screen_size(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), ctx), near_size);
  EXPECT_FLOAT_EQ(near_size, 0.1f);  // a 2 m diameter over 20 m
}

TEST(DrawTree, PassFilterDrawsAProxyOnlyInShadowPasses) {
  SceneAsset asset;
  MaterialAsset m;
  const uint32_t mat = add_material(asset, m);
  const uint32_t detailed = add_box(asset, glm::vec3(1.0f), glm::mat4(1.0f), mat);
  const uint32_t proxy = add_box(asset, glm::vec3(1.1f), glm::mat4(1.0f), mat);
  DrawTree tree;
  tree.nodes = {{DrawNodeKind::pass_filter, 0, 1, kDrawPassMain},
                {DrawNodeKind::parts, 0, 1, 0},
                {DrawNodeKind::pass_filter, 1, 1, kDrawPassShadow},
                {DrawNodeKind::parts, 1, 1, 0}};
  // The root is a pass filter for both passes over the two filters.
  tree.nodes.insert(tree.nodes.begin(), {DrawNodeKind::pass_filter, 2, 2, kDrawPassMain | kDrawPassShadow});
  tree.children = {2, 4, 1, 3};
  tree.lod_min_screen.assign(tree.children.size(), 0.0f);
  tree.parts = {{primitive_offsets(asset)[detailed], mat, 0}, {primitive_offsets(asset)[proxy], mat, 0}};
  DrawContext ctx;
  std::vector<DrawPart> main_parts, shadow_parts;
  ctx.pass = kDrawPassMain;
  evaluate_draw_tree(tree, glm::mat4(1.0f), glm::mat4(1.0f), ctx, main_parts);
  ctx.pass = kDrawPassShadow;
  evaluate_draw_tree(tree, glm::mat4(1.0f), glm::mat4(1.0f), ctx, shadow_parts);
  ASSERT_EQ(main_parts.size(), 1u);
  ASSERT_EQ(shadow_parts.size(), 1u);
  EXPECT_EQ(main_parts[0].primitive, primitive_offsets(asset)[detailed]);
  EXPECT_EQ(shadow_parts[0].primitive, primitive_offsets(asset)[proxy]);
}

}  // namespace
}  // namespace halogen::render
