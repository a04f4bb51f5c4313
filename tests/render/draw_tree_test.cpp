// Culling kernels and DrawTree evaluation (LOD by screen size, pass filters).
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
