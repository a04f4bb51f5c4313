// The skinned Fox through the whole frame: AnimationSystem -> extraction -> DeferredRenderer,
// drawn from the frame's skinned vertices in the geometry pass, the sun's cascades and a spot
// light's shadow map, under the validation layer. Mid-walk it matches its golden and differs
// from the rest pose; its motion vectors carry the animation (last frame's skinned positions).
#include <cstdio>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::gameplay {
namespace {

constexpr uint32_t kWidth = 320, kHeight = 180;
constexpr uint32_t kWalk = 1;

// The Fox (scaled to ~1.5 m) on a floor, a casting sun with two cascades and a casting spot.
struct FoxLevel {
  render::SceneAsset asset = render::load_gltf(render::asset_path("gltf/Fox/Fox.glb"));
  std::vector<render::DrawTree> trees;
  std::vector<SkinnedModel> models;
  ecs::Registry registry;
  ecs::Entity fox;
  jobs::JobScheduler scheduler{jobs::SchedulerConfig{.threads = 2}};
  std::unique_ptr<AnimationSystem> animation;  // made once `models` is filled (it keeps a span)
  FrameExtractor extractor;

  explicit FoxLevel(bool animated) {
    render::MaterialAsset floor_material;
    floor_material.base_color = glm::vec4(0.55f, 0.55f, 0.5f, 1.0f);
    floor_material.metallic = 0.0f;
    const uint32_t floor = render::add_plane(asset, 6.0f, glm::mat4(1.0f), render::add_material(asset, floor_material));
    models.push_back(make_skinned_model(asset, 0));
    animation = std::make_unique<AnimationSystem>(models);
    trees.push_back(render::single_mesh_tree(asset, 0));
    trees.push_back(render::single_mesh_tree(asset, floor));

    const ecs::Entity f = registry.create();
    registry.emplace<Transform>(f);
    registry.emplace<WorldTransform>(f);
    registry.emplace<MeshRenderer>(f, MeshRenderer{1});
    fox = registry.create();
    Transform t;
    t.scale = glm::vec3(0.01f);
    registry.emplace<Transform>(fox, t);
    registry.emplace<WorldTransform>(fox);
    registry.emplace<MeshRenderer>(fox, MeshRenderer{0});
    registry.emplace<SkinnedMesh>(fox, SkinnedMesh{0});
    if (animated) {
      Animator a;
      a.clip = kWalk;
      a.time = 0.35f;  // mid-stride: legs apart
      registry.emplace<Animator>(fox, a);
    }
    SunComponent sun;
    sun.sun.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.6f));
    sun.sun.intensity = 1.6f;
    sun.sun.cast_shadows = true;
    sun.sun.cascades.count = 2;
    sun.sun.cascades.shadow_distance = 8.0f;
    registry.emplace<SunComponent>(registry.create(), sun);
    const ecs::Entity spot = registry.create();
    Transform st;
    st.position = {1.2f, 2.2f, 1.0f};
    st.rotation = glm::quat_cast(glm::inverse(glm::lookAt(glm::vec3(st.position), glm::vec3(0, 0.3f, -0.1f), glm::vec3(0, 1, 0))));
    registry.emplace<Transform>(spot, st);
    registry.emplace<WorldTransform>(spot);
    LightComponent l;
    l.light.type = render::LocalLightType::spot;
    l.light.radius = 5.0f;
    l.light.intensity = 2.0f;
    l.light.color = glm::vec3(1.0f, 0.85f, 0.7f);
    l.light.outer_angle = 0.6f;
    l.light.inner_angle = 0.45f;
    l.light.cast_shadows = true;
    registry.emplace<LightComponent>(spot, l);
  }
  static CameraView camera() {
    CameraView c;
    c.world = glm::inverse(glm::lookAt(glm::vec3(2.1f, 0.75f, 0.5f), glm::vec3(0.0f, 0.35f, -0.1f), glm::vec3(0, 1, 0)));
    c.yfov = 0.6f;
    c.aspect = float(kWidth) / float(kHeight);
    c.zfar = 30.0f;
    return c;
  }
  // One simulation step of `dt`, then the frame's description.
  render::FrameDescription step(float dt) {
    render::FrameDescription frame;
    ExtractionStats stats;
    update_world_transforms(registry);
    const jobs::JobStatus s = scheduler.run_main([&] {
      animation->update(scheduler, registry, dt);
      extractor.extract(scheduler, registry, trees, camera(), frame, stats);
    });
    EXPECT_TRUE(s.ok()) << s.message;
    registry.advance_frame();
    frame.ambient = glm::vec3(0.12f);
    frame.background = glm::vec3(0.3f, 0.4f, 0.5f);
    return frame;
  }
};

class SkinnedRender : public testing::VulkanTest {};

TEST_F(SkinnedRender, FoxMidWalkMatchesGoldenAndDiffersFromTheRestPose) {
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {kWidth, kHeight});
  FoxLevel walking(true);
  const auto scene = renderer.upload(walking.asset);
  const render::FrameDescription frame = walking.step(0.0f);
  ASSERT_EQ(frame.skinned_vertices.size(), 1728u);
  ASSERT_EQ(frame.shadow_lists.size(), 1u);
  const render::FrameStats stats = renderer.render(frame, *scene);
  EXPECT_EQ(stats.skinned_draws, 1u);
  EXPECT_EQ(stats.draws, 2u);
  EXPECT_EQ(stats.cascades, 2u);
  EXPECT_GE(stats.cascade_draws, 2u);  // the Fox in its cascades (the floor too)
  EXPECT_EQ(stats.shadow_maps, 1u);
  auto skinned_parts = [](const std::vector<render::DrawPart>& parts) {
    uint32_t n = 0;
    for (const render::DrawPart& p : parts) n += p.skinned_vertex_offset >= 0 ? 1 : 0;
    return n;
  };
  EXPECT_EQ(skinned_parts(frame.shadow_lists[0].parts), 1u);
  EXPECT_EQ(skinned_parts(frame.sun_shadow.parts[0]), 1u);
  const render::HostImage walk = renderer.read_output();
  const testing::CompareReport r = testing::check_golden("fox_walk_mid_stride", walk);
  EXPECT_TRUE(r.passed) << r.message;

  FoxLevel resting(false);
  const render::FrameDescription rest_frame = resting.step(0.0f);
  renderer.render(rest_frame, *scene);
  const testing::CompareReport diff = testing::compare_images(walk, renderer.read_output());
  std::printf("mid-walk against the rest pose: %s\n", diff.message.c_str());
  EXPECT_FALSE(diff.passed) << "mid-walk looks like the rest pose: " << diff.message;
  EXPECT_GT(diff.failing_pixels, diff.pixels / 100) << diff.message;
}

// Motion vectors: the Fox stands still (no object or camera motion), so every bit of motion in
// RT2 comes from last frame's skinned positions. Without them the same frame has none.
TEST_F(SkinnedRender, MotionVectorsOfAStandingFoxComeFromLastFramesSkinnedPositions) {
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {kWidth, kHeight});
  FoxLevel level(true);
  level.registry.write<Animator>(level.fox).clip = 2;  // the run: fast limbs
  const auto scene = renderer.upload(level.asset);
  level.step(0.0f);
  render::FrameDescription frame = level.step(1.0f / 30.0f);
  auto moving_pixels = [&](const render::FrameDescription& f) {
    renderer.settings().view = render::GBufferView::final_image;
    renderer.render(f, *scene);
    const render::HostImage rt2 = renderer.read_gbuffer(2);
    const auto* px = reinterpret_cast<const uint8_t*>(rt2.pixels.data());
    const uint8_t still_x = px[0], still_y = px[1];  // the top-left corner: background
    std::size_t moving = 0;
    for (std::size_t p = 0; p < std::size_t(kWidth) * kHeight; ++p)
      moving += (px[p * 4] != still_x || px[p * 4 + 1] != still_y) ? 1 : 0;
    return moving;
  };
  const std::size_t animated = moving_pixels(frame);
  frame.skinned_prev_positions.clear();  // as if the frame had no history
  const std::size_t without_history = moving_pixels(frame);
  std::printf("pixels with motion: %zu with last frame's skinned positions, %zu without\n", animated,
              without_history);
  EXPECT_GT(animated, 100u);
  EXPECT_EQ(without_history, 0u);
}

TEST_F(SkinnedRender, SkinnedDrawPartsOutsideTheFramesVerticesAreRejectedBeforeRecording) {
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {64, 36});
  FoxLevel level(true);
  const auto scene = renderer.upload(level.asset);
  render::FrameDescription frame = level.step(0.0f);
  ASSERT_FALSE(frame.opaque.empty());
  render::FrameDescription bad = frame;
  for (render::DrawPart& p : bad.opaque)
    if (p.skinned_vertex_offset >= 0) p.skinned_vertex_offset = 100;  // 100 + 1728 > 1728
  try {
    renderer.render(bad, *scene);
    ADD_FAILURE() << "accepted";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("opaque draws primitive 0 from skinned vertices 100..1828 of 1728"),
              std::string::npos)
        << e.what();
  }
  bad = frame;
  bad.sun_shadow.parts[0][0].skinned_vertex_offset = -7;
  EXPECT_THROW(renderer.render(bad, *scene), render::Error);
  bad = frame;
  bad.skinned_prev_positions.pop_back();
  EXPECT_THROW(renderer.render(bad, *scene), render::Error);
  bad = frame;
  bad.skinned_vertices.clear();
  bad.skinned_prev_positions.clear();
  EXPECT_THROW(renderer.render(bad, *scene), render::Error);
  renderer.render(frame, *scene);  // and the good frame still renders
}

// The skinned vertex buffer grows: more Foxes each frame, each frame drawn whole.
TEST_F(SkinnedRender, PerFrameSkinnedVertexBufferGrowsAsMeshesAreAdded) {
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {64, 36});
  FoxLevel level(true);
  const auto scene = renderer.upload(level.asset);
  std::size_t foxes = 1;
  for (int extra = 1; extra <= 5; extra += 2) {
    for (int i = 0; i < extra; ++i) {
      const ecs::Entity e = level.registry.create();
      Transform t;
      t.position = {0.0f, 0.0f, -0.5f * float(i + 1)};
      t.scale = glm::vec3(0.01f);
      level.registry.emplace<Transform>(e, t);
      level.registry.emplace<WorldTransform>(e);
      level.registry.emplace<MeshRenderer>(e, MeshRenderer{0});
      level.registry.emplace<SkinnedMesh>(e, SkinnedMesh{0});
    }
    foxes += std::size_t(extra);
    const render::FrameDescription frame = level.step(0.1f);
    EXPECT_EQ(frame.skinned_vertices.size(), 1728u * foxes);
    uint32_t skinned_parts = 0;
    for (const render::DrawPart& p : frame.opaque) skinned_parts += p.skinned_vertex_offset >= 0 ? 1 : 0;
    const render::FrameStats stats = renderer.render(frame, *scene);
    EXPECT_GT(skinned_parts, 1u);
    EXPECT_EQ(stats.skinned_draws, skinned_parts);
  }
}

}  // namespace
}  // namespace halogen::gameplay
