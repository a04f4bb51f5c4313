// Extraction of transparents (label `transparent`): alpha-blended parts leave the display list
// for FrameDescription::transparent, back to front, each with the four lights that matter most
// at its object; they cast no shadow; the lists are the same for one and four workers.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/procedural.h"
#include "halogen/render/transparent.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

// A floor, a row of six glass panes going away from the camera and an opaque crate behind
// them, a shadow-casting spot light over the row and five point lights along it.
struct GlassLevel {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;

  GlassLevel() {
    render::MaterialAsset grey;
    grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    render::MaterialAsset glass = grey;
    glass.base_color.a = 0.4f;
    glass.alpha_blend = true;
    const uint32_t opaque = render::add_material(asset, grey);
    const uint32_t clear = render::add_material(asset, glass);
    trees.push_back(render::single_mesh_tree(asset, render::add_plane(asset, 40.0f, glm::mat4(1.0f), opaque)));
    trees.push_back(render::single_mesh_tree(asset, render::add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), opaque)));
    trees.push_back(render::single_mesh_tree(asset, render::add_box(asset, {0.8f, 0.8f, 0.02f}, glm::mat4(1.0f), clear)));
    asset.instances.clear();
    spawn(0, {});
    for (int i = 0; i < 6; ++i) spawn(2, {0.3f * float(i % 2), 1.0f, -1.5f * float(i)});  // nearest first
    spawn(1, {0.0f, 0.5f, -10.0f});
    for (int i = 0; i < 5; ++i) light({1.0f, 1.5f, -2.0f * float(i)}, 2.5f, 1.0f + 0.25f * float(i), false);
    light({0.0f, 4.0f, -4.0f}, 8.0f, 1.0f, true);
    update_world_transforms(registry);
  }
  void spawn(uint32_t tree, glm::vec3 p) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{glm::dvec3(p)});
    registry.emplace<WorldTransform>(e);
    registry.emplace<MeshRenderer>(e, MeshRenderer{tree});
  }
  void light(glm::vec3 p, float radius, float intensity, bool spot_with_shadow) {
    const ecs::Entity e = registry.create();
    Transform t{glm::dvec3(p)};
    if (spot_with_shadow)  // pointing down (-Z of the light's frame along -Y)
      t.rotation = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));
    registry.emplace<Transform>(e, t);
    registry.emplace<WorldTransform>(e);
    LightComponent l;
    l.light.radius = radius;
    l.light.intensity = intensity;
    if (spot_with_shadow) {
      l.light.type = render::LocalLightType::spot;
      l.light.outer_angle = 0.9f;
      l.light.inner_angle = 0.7f;
      l.light.cast_shadows = true;
    }
    registry.emplace<LightComponent>(e, l);
  }
};

render::FrameDescription extract(uint32_t workers, GlassLevel& level, ExtractionStats& stats) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  ExtractionSettings settings;
  settings.grain = 2;
  FrameExtractor extractor(settings);
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::vec3(0.5f, 2.0f, 6.0f), glm::vec3(0.0f, 1.0f, -4.0f), glm::vec3(0, 1, 0)));
  c.aspect = 16.0f / 9.0f;
  c.zfar = 60.0f;
  render::FrameDescription frame;
  const jobs::JobStatus status =
      scheduler.run_main([&] { extractor.extract(scheduler, level.registry, level.trees, c, frame, stats); });
  EXPECT_TRUE(status.ok()) << status.message;
  return frame;
}

TEST(TransparentExtraction, GlassLeavesTheDisplayListBackToFrontWithItsFourLightsAndNoShadow) {
  GlassLevel level;
  ExtractionStats stats;
  const render::FrameDescription f = extract(2, level, stats);
  ASSERT_EQ(f.transparent.size(), 6u);
  EXPECT_EQ(stats.transparent_parts, 6u);
  EXPECT_EQ(f.opaque.size(), 2u);  // the floor and the crate
  for (const render::DrawPart& p : f.opaque) EXPECT_FALSE(p.flags & render::kDrawTransparent);
  for (std::size_t i = 1; i < f.transparent.size(); ++i)
    EXPECT_GT(f.transparent[i - 1].view_depth, f.transparent[i].view_depth) << i;
  // Spawned nearest first, drawn farthest first: the last pane (z = -7.5) comes first.
  EXPECT_FLOAT_EQ(f.transparent.front().part.world[3].z - f.transparent.back().part.world[3].z, -7.5f);
  for (const render::TransparentPart& t : f.transparent) {
    const render::Bounds world = render::transform_bounds({glm::vec3(-0.8f, -0.8f, -0.02f), glm::vec3(0.8f, 0.8f, 0.02f)},
                                                          t.part.world);
    EXPECT_EQ(t.lights, render::pick_transparent_lights(f.lights, world));
    EXPECT_NE(t.lights[0], render::kNoLight);
  }
  // The shadow-casting spot's list has the crate and the floor, never glass.
  ASSERT_EQ(f.shadow_lists.size(), 1u);
  for (const render::DrawPart& p : f.shadow_lists[0].parts) EXPECT_FALSE(p.flags & render::kDrawTransparent);
  EXPECT_FALSE(f.shadow_lists[0].parts.empty());
}

TEST(TransparentExtraction, TheListIsTheSameForOneAndFourWorkers) {
  GlassLevel level;
  ExtractionStats s1, s4;
  const render::FrameDescription one = extract(1, level, s1);
  const render::FrameDescription four = extract(4, level, s4);
  ASSERT_EQ(one.transparent.size(), four.transparent.size());
  for (std::size_t i = 0; i < one.transparent.size(); ++i) {
    EXPECT_EQ(one.transparent[i].part.world, four.transparent[i].part.world) << i;
    EXPECT_EQ(one.transparent[i].lights, four.transparent[i].lights) << i;
    EXPECT_EQ(one.transparent[i].view_depth, four.transparent[i].view_depth) << i;
  }
}

TEST(TransparentExtraction, PerPrimitiveSortingOrdersThePartsOfOneObject) {
  // One object of two glass parts, the near one first in its tree: by the object's bounds both
  // sort at one depth and keep that order (near drawn first, wrong); by their own primitives'
  // bounds the far part is drawn first.
  ecs::Registry registry;
  render::DrawTree tree;
  tree.nodes.push_back({render::DrawNodeKind::parts, 0, 2});
  tree.parts = {{0, 0, render::kDrawTransparent}, {1, 0, render::kDrawTransparent}};
  tree.bounds_min = glm::vec3(-1.0f, -1.0f, -3.5f);
  tree.bounds_max = glm::vec3(1.0f, 1.0f, 1.5f);
  const std::vector<render::DrawTree> trees = {tree};
  const ecs::Entity e = registry.create();
  registry.emplace<Transform>(e, Transform{glm::dvec3(0.0, 1.0, -2.0)});
  registry.emplace<WorldTransform>(e);
  registry.emplace<MeshRenderer>(e, MeshRenderer{0});
  update_world_transforms(registry);
  const std::vector<render::Bounds> primitives = {{glm::vec3(-1.0f, -1.0f, 0.5f), glm::vec3(1.0f, 1.0f, 1.5f)},     // near
                                                  {glm::vec3(-1.0f, -1.0f, -3.5f), glm::vec3(1.0f, 1.0f, -2.5f)}};  // far
  jobs::JobScheduler scheduler(jobs::SchedulerConfig{.threads = 2});
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.0f, 6.0f), glm::vec3(0.0f, 1.0f, -4.0f), glm::vec3(0, 1, 0)));
  for (bool per_primitive : {false, true}) {
    ExtractionSettings settings;
    settings.transparent_per_primitive = per_primitive;
    FrameExtractor extractor(settings);
    extractor.set_primitive_bounds(primitives);
    render::FrameDescription frame;
    ExtractionStats stats;
    ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, registry, trees, c, frame, stats); }).ok());
    ASSERT_EQ(frame.transparent.size(), 2u);
    EXPECT_EQ(frame.transparent[0].part.primitive, per_primitive ? 1u : 0u) << per_primitive;
    if (per_primitive) EXPECT_GT(frame.transparent[0].view_depth, frame.transparent[1].view_depth + 3.0f);
    else EXPECT_EQ(frame.transparent[0].view_depth, frame.transparent[1].view_depth);
  }
}

}  // namespace
}  // namespace halogen::gameplay
