// Extraction of skinned meshes: culled by this frame's skinned bounds (an animated limb far
// outside the rest pose's bounds is kept, in the view and in a light's shadow list), their
// vertices copied into the frame in entity order and their DrawParts pointing there.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/culling.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"

namespace halogen::gameplay {
namespace {

// A 1 m box skinned entirely to joint 1, whose one clip slides it 20 m along +x in 1 s.
render::SceneAsset sliding_box() {
  render::SceneAsset a;
  a.source = "sliding_box";
  render::MaterialAsset grey;
  grey.metallic = 0.0f;
  const uint32_t mesh = render::add_box(a, glm::vec3(0.5f), glm::mat4(1.0f), render::add_material(a, grey));
  render::PrimitiveAsset& p = a.meshes[mesh].primitives[0];
  p.skin_first = 0;
  render::SkinVertex on_joint_1;
  on_joint_1.joints = {1, 0, 0, 0};
  a.skin_vertices.assign(p.vertex_count, on_joint_1);
  a.instances[0].skin = 0;
  a.nodes.resize(2);
  a.nodes[1].parent = 0;
  a.skins.push_back({"skin", {0, 1}, {glm::mat4(1.0f), glm::mat4(1.0f)}});
  render::AnimationAsset slide;
  slide.samplers.push_back({render::Interpolation::linear, {0.0f, 1.0f}, {glm::vec4(0.0f), glm::vec4(20, 0, 0, 0)}});
  slide.channels.push_back({1, render::AnimationPath::translation, 0});
  slide.duration = 1.0f;
  a.animations.push_back(slide);
  return a;
}

struct SlidingLevel {
  render::SceneAsset asset = sliding_box();
  std::vector<render::DrawTree> trees{render::single_mesh_tree(asset, 0)};
  std::vector<SkinnedModel> models{make_skinned_model(asset, 0)};
  ecs::Registry registry;
  jobs::JobScheduler scheduler{jobs::SchedulerConfig{.threads = 2}};
  AnimationSystem animation{models};
  FrameExtractor extractor;

  ecs::Entity spawn(glm::vec3 position, float time) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{position});
    registry.emplace<WorldTransform>(e);
    registry.emplace<MeshRenderer>(e, MeshRenderer{0});
    registry.emplace<SkinnedMesh>(e, SkinnedMesh{0});
    Animator a;
    a.time = time;
    a.loop = false;
    registry.emplace<Animator>(e, a);
    return e;
  }
  // Looks at x = 20 from 5 m away: the rest pose (around the origin) is far outside the view.
  static CameraView camera() {
    CameraView c;
    c.world = glm::inverse(glm::lookAt(glm::vec3(20, 0, 5), glm::vec3(20, 0, 0), glm::vec3(0, 1, 0)));
    c.yfov = 0.6f;
    c.aspect = 16.0f / 9.0f;
    c.zfar = 50.0f;
    return c;
  }
  render::FrameDescription frame(ExtractionStats& stats) {
    render::FrameDescription f;
    update_world_transforms(registry);
    const jobs::JobStatus s = scheduler.run_main([&] {
      animation.update(scheduler, registry, 0.0f);
      extractor.extract(scheduler, registry, trees, camera(), f, stats);
    });
    EXPECT_TRUE(s.ok()) << s.message;
    return f;
  }
};

TEST(SkinnedExtraction, AnimatedLimbOutsideTheRestPoseBoundsIsKeptByCulling) {
  SlidingLevel level;
  const ecs::Entity box = level.spawn(glm::vec3(0.0f), 1.0f);  // slid to x = 20
  // The rest pose's bounds alone would cull it.
  const render::Frustum frustum = [&] {
    const render::View v = render::make_view(SlidingLevel::camera().world, 0.6f, 16.0f / 9.0f, 0.05f, 50.0f);
    return render::frustum_from(v.proj * v.view);
  }();
  const render::DrawTree& tree = level.trees[0];
  const glm::vec4 rest = render::bounding_sphere(tree.bounds_min, tree.bounds_max, glm::mat4(1.0f));
  ASSERT_FALSE(render::sphere_visible(frustum, glm::vec3(rest), rest.w));

  ExtractionStats stats;
  const render::FrameDescription f = level.frame(stats);
  const SkinnedMesh& mesh = level.registry.get<SkinnedMesh>(box);
  EXPECT_NEAR(mesh.bounds.min.x, 19.5f, 1e-5f);
  EXPECT_NEAR(mesh.bounds.max.x, 20.5f, 1e-5f);
  EXPECT_EQ(stats.objects_culled, 0u);
  ASSERT_EQ(f.opaque.size(), 1u);
  EXPECT_EQ(f.opaque[0].skinned_vertex_offset, 0);
  ASSERT_EQ(f.skinned_vertices.size(), mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) ASSERT_EQ(f.skinned_vertices[v].position, mesh.vertices[v].position);
  ASSERT_EQ(f.skinned_prev_positions.size(), f.skinned_vertices.size());

  // Back at the rest pose it is culled: the bounds follow the animation both ways.
  level.registry.write<Animator>(box).time = 0.0f;
  const render::FrameDescription back = level.frame(stats);
  EXPECT_EQ(stats.objects_culled, 1u);
  EXPECT_TRUE(back.opaque.empty());
}

TEST(SkinnedExtraction, ShadowListsCullWithTheSkinnedBoundsToo) {
  SlidingLevel level;
  level.spawn(glm::vec3(0.0f), 1.0f);
  const ecs::Entity spot = level.registry.create();
  Transform t;
  t.position = {20.0f, 6.0f, 0.0f};  // above where the box slid to, looking down
  t.rotation = glm::quat_cast(glm::inverse(glm::lookAt(glm::vec3(0.0f), glm::vec3(0, -1, 0), glm::vec3(0, 0, -1))));
  level.registry.emplace<Transform>(spot, t);
  level.registry.emplace<WorldTransform>(spot);
  LightComponent l;
  l.light.type = render::LocalLightType::spot;
  l.light.radius = 10.0f;
  l.light.outer_angle = 0.4f;
  l.light.cast_shadows = true;
  level.registry.emplace<LightComponent>(spot, l);
  ExtractionStats stats;
  const render::FrameDescription f = level.frame(stats);
  ASSERT_EQ(f.shadow_lists.size(), 1u);
  ASSERT_EQ(f.shadow_lists[0].parts.size(), 1u);
  EXPECT_EQ(f.shadow_lists[0].parts[0].skinned_vertex_offset, 0);
  EXPECT_EQ(stats.shadow_objects_culled, 0u);
}

TEST(SkinnedExtraction, EachSkinnedMeshGetsItsOwnRangeOfTheFramesVerticesInEntityOrder) {
  SlidingLevel level;
  const ecs::Entity a = level.spawn(glm::vec3(0, 0, 0), 1.0f);
  const ecs::Entity b = level.spawn(glm::vec3(0, 1.5f, 0), 0.975f);  // 0.5 m left of a, above it
  ExtractionStats stats;
  const render::FrameDescription f = level.frame(stats);
  const std::size_t n = level.models[0].rest.size();
  ASSERT_EQ(f.skinned_vertices.size(), 2 * n);
  ASSERT_EQ(f.opaque.size(), 2u);
  EXPECT_EQ(f.opaque[0].skinned_vertex_offset, 0);
  EXPECT_EQ(f.opaque[1].skinned_vertex_offset, int32_t(n));
  EXPECT_EQ(f.skinned_vertices[n].position, level.registry.get<SkinnedMesh>(b).vertices[0].position);
  EXPECT_EQ(f.skinned_vertices[0].position, level.registry.get<SkinnedMesh>(a).vertices[0].position);
  // The entity's world matrix still places the skinned vertices (they stay in object space).
  EXPECT_FLOAT_EQ(f.opaque[1].world[3].y, 1.5f);
}

TEST(SkinnedExtraction, AMeshNotYetSkinnedIsDrawnFromTheScenesVertices) {
  SlidingLevel level;
  level.spawn(glm::vec3(0.0f), 1.0f);
  ExtractionStats stats;
  render::FrameDescription f;
  update_world_transforms(level.registry);
  const jobs::JobStatus s = level.scheduler.run_main(
      [&] { level.extractor.extract(level.scheduler, level.registry, level.trees, SlidingLevel::camera(), f, stats); });
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(f.skinned_vertices.empty());
  EXPECT_TRUE(f.opaque.empty()) << "culled by the rest pose's bounds";
}

}  // namespace
}  // namespace halogen::gameplay
