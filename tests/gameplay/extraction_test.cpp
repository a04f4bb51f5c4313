// Extraction jobs: ECS render components -> FrameDescription, culled, deterministic for any
// worker count, and rendered by the backend like a hand-built frame.
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/job_executor.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/cascades.h"
#include "halogen/render/culling.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::gameplay {
namespace {

// A level: a floor and a 12 x 12 field of boxes around the origin (or around `offset`), some
// behind the camera, plus lights inside and outside the view.
struct Level {
  render::SceneAsset asset;
  std::vector<render::DrawTree> trees;
  ecs::Registry registry;
  glm::dvec3 offset{0.0};

  explicit Level(glm::dvec3 at = glm::dvec3(0.0)) : offset(at) {
    render::MaterialAsset grey;
    grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    grey.metallic = 0.0f;
    const uint32_t mat = render::add_material(asset, grey);
    const uint32_t floor = render::add_plane(asset, 40.0f, glm::mat4(1.0f), mat);
    const uint32_t box = render::add_box(asset, glm::vec3(0.4f), glm::mat4(1.0f), mat);
    asset.instances.clear();  // placement comes from the ECS, not the asset
    trees.push_back(render::single_mesh_tree(asset, floor));
    trees.push_back(render::single_mesh_tree(asset, box));
    spawn_mesh(0, {});
    for (int z = 0; z < 12; ++z)
      for (int x = 0; x < 12; ++x) spawn_mesh(1, {-11.0f + 2.0f * x, 0.4f, -11.0f + 2.0f * z});
    spawn_light({0.0f, 0.6f, -2.0f}, 2.0f);   // in view
    spawn_light({0.0f, 0.6f, 30.0f}, 2.0f);   // behind the camera
    spawn_light({-3.0f, 0.6f, -6.0f}, 2.5f);  // in view
    SunComponent sun;
    sun.sun.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.3f));
    sun.sun.intensity = 0.4f;
    registry.emplace<SunComponent>(registry.create(), sun);
    update_world_transforms(registry);
  }
  void spawn_mesh(uint32_t tree, glm::vec3 p) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{offset + glm::dvec3(p)});
    registry.emplace<WorldTransform>(e);
    registry.emplace<MeshRenderer>(e, MeshRenderer{tree});
  }
  void spawn_light(glm::vec3 p, float radius) {
    const ecs::Entity e = registry.create();
    registry.emplace<Transform>(e, Transform{offset + glm::dvec3(p)});
    registry.emplace<WorldTransform>(e);
    LightComponent l;
    l.light.radius = radius;
    l.light.color = glm::vec3(1.0f, 0.8f, 0.6f);
    registry.emplace<LightComponent>(e, l);
  }
};

CameraView camera(glm::dvec3 offset = glm::dvec3(0.0)) {
  CameraView c;
  c.world = glm::inverse(glm::lookAt(glm::vec3(0.0f, 3.0f, 8.0f), glm::vec3(0.0f, 0.0f, -2.0f), glm::vec3(0, 1, 0)));
  c.world[3] += glm::dvec4(offset, 0.0);
  c.aspect = 320.0f / 180.0f;
  c.zfar = 40.0f;
  return c;
}

render::FrameDescription extract_with(uint32_t workers, Level& level, ExtractionStats& stats, std::size_t grain = 16,
                                      bool camera_relative = true, const CameraView* view = nullptr) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  ExtractionSettings settings;
  settings.grain = grain;
  settings.camera_relative = camera_relative;
  FrameExtractor extractor(settings);
  render::FrameDescription frame;
  const jobs::JobStatus status = scheduler.run_main(
      [&] { extractor.extract(scheduler, level.registry, level.trees, view ? *view : camera(level.offset), frame, stats); });
  EXPECT_TRUE(status.ok()) << status.message;
  return frame;
}

TEST(Extraction, CullsObjectsAndLightsOutsideTheFrustum) {
  Level level;
  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  EXPECT_EQ(stats.objects, 1u + 144u);
  EXPECT_EQ(stats.lights, 3u);
  EXPECT_EQ(stats.lights_culled, 1u);
  EXPECT_EQ(stats.suns, 1u);
  ASSERT_EQ(frame.lights.size(), 2u);
  // The frame is camera-relative: the origin is the camera, positions are relative to it.
  EXPECT_LT(glm::distance(frame.origin, glm::dvec3(0.0, 3.0, 8.0)), 1e-5);
  EXPECT_EQ(glm::vec3(frame.view.view[3]), glm::vec3(0.0f)) << "the view has no translation";
  EXPECT_FLOAT_EQ(frame.lights[0].position.z, -2.0f - 8.0f);  // ECS order kept
  // Brute force: every box whose bounding sphere meets the frustum, and nothing else.
  const render::Frustum f = render::frustum_from(frame.view.proj * frame.view.view);
  uint32_t expected = 0;
  level.registry.view<const WorldTransform, const MeshRenderer>().each([&](const WorldTransform& w, const MeshRenderer& m) {
    const render::DrawTree& t = level.trees[m.draw_tree];
    const glm::vec4 s = render::bounding_sphere(t.bounds_min, t.bounds_max, relative_to(w.world, frame.origin));
    expected += render::sphere_visible(f, glm::vec3(s), s.w) ? 1 : 0;
  });
  EXPECT_EQ(frame.opaque.size(), expected);
  EXPECT_GT(stats.objects_culled, 20u);  // the rows behind and beside the camera
  EXPECT_EQ(stats.objects_culled + expected, stats.objects);
}

// Camera-relative frames (docs/STABILITY.md "Far from the origin"): the level and the camera
// moved 1000 km away give the same frame, to float rounding, as at the origin; with the world's
// origin instead, the matrices lose their low bits (6 cm steps at 1e6 m).
TEST(Extraction, CameraRelativeFramesAreTheSameWhereverTheLevelIs) {
  const glm::dvec3 far(1e6, 250.0, -1e6);
  Level home, away(far);
  ExtractionStats s0, s1, s2;
  const render::FrameDescription at_home = extract_with(2, home, s0);
  const render::FrameDescription relative = extract_with(2, away, s1);
  const render::FrameDescription absolute = extract_with(2, away, s2, 16, /*camera_relative=*/false);
  EXPECT_EQ(relative.origin, at_home.origin + far);
  EXPECT_EQ(absolute.origin, glm::dvec3(0.0));
  ASSERT_EQ(relative.opaque.size(), at_home.opaque.size());
  ASSERT_EQ(relative.lights.size(), at_home.lights.size());
  float relative_error = 0.0f, absolute_error = 0.0f;
  for (std::size_t i = 0; i < at_home.opaque.size(); ++i) {
    const glm::mat4 home_clip = at_home.view.proj * at_home.view.view * at_home.opaque[i].world;
    const glm::mat4 rel_clip = relative.view.proj * relative.view.view * relative.opaque[i].world;
    const glm::mat4 abs_clip = absolute.view.proj * absolute.view.view * absolute.opaque[i].world;
    for (int c = 0; c < 4; ++c) {
      relative_error = std::max(relative_error, glm::length(rel_clip[c] - home_clip[c]));
      absolute_error = std::max(absolute_error, glm::length(abs_clip[c] - home_clip[c]));
    }
  }
  for (std::size_t i = 0; i < at_home.lights.size(); ++i)
    EXPECT_LT(glm::length(relative.lights[i].position - at_home.lights[i].position), 1e-5f);
  EXPECT_LT(relative_error, 1e-5f) << "object to clip, camera-relative at 1e6 m";
  EXPECT_GT(absolute_error, 1e-2f) << "object to clip, world origin at 1e6 m (expected to break)";
}

// Motion vectors far from the origin: the camera moved 10 cm since last frame, one box moved
// and the frame lies between ticks. Each object's last-frame clip position
// (prev_view_proj * prev_world, both in this frame's space) is the same at 1e6 m as at home.
TEST(Extraction, CameraRelativeMotionVectorsAreTheSameWhereverTheLevelIs) {
  const glm::dvec3 far(1e6, 250.0, -1e6);
  auto run = [&](glm::dvec3 at) {
    Level level(at);
    level.registry.advance_frame();
    level.registry.view<const MeshRenderer, Transform>().each([&](ecs::Entity e, const MeshRenderer& m, Transform&) {
      if (m.draw_tree == 1 && e.index == 5) level.registry.write<Transform>(e).position.x += 0.05;
    });
    update_world_transforms(level.registry);
    CameraView c = camera(at);
    c.has_prev = true;
    c.prev_world = c.world;
    c.prev_world[3].x -= 0.1;
    c.prev_proj = render::perspective(c.yfov, c.aspect, c.znear, c.zfar);
    c.tick_alpha = 0.5f;
    ExtractionStats stats;
    return extract_with(2, level, stats, 16, true, &c);
  };
  const render::FrameDescription home = run(glm::dvec3(0.0)), away = run(far);
  ASSERT_EQ(home.opaque.size(), away.opaque.size());
  float worst = 0.0f, moved = 0.0f;
  for (std::size_t i = 0; i < home.opaque.size(); ++i) {
    const glm::mat4 a = home.view.prev_view_proj * home.opaque[i].prev_world;
    const glm::mat4 b = away.view.prev_view_proj * away.opaque[i].prev_world;
    const glm::mat4 now = home.view.proj * home.view.view * home.opaque[i].world;
    for (int c = 0; c < 4; ++c) {
      worst = std::max(worst, glm::length(a[c] - b[c]));
      moved = std::max(moved, glm::length(a[3] - now[3]));
    }
  }
  EXPECT_GT(moved, 0.01f) << "the camera's motion must show in last frame's clip positions";
  EXPECT_LT(worst, 1e-5f) << "last frame's clip positions at 1e6 m differ from the level at home";
}

TEST(Extraction, DisplayListIsIdenticalForOneAndManyWorkers) {
  Level level;
  ExtractionStats s1, s4;
  const render::FrameDescription one = extract_with(1, level, s1, 7);
  const render::FrameDescription four = extract_with(4, level, s4, 7);
  ASSERT_EQ(one.opaque.size(), four.opaque.size());
  for (std::size_t i = 0; i < one.opaque.size(); ++i) {
    EXPECT_EQ(one.opaque[i].primitive, four.opaque[i].primitive);
    EXPECT_EQ(one.opaque[i].world, four.opaque[i].world) << "draw " << i;
  }
}

TEST(TransformSystem, OnlyMovedEntitiesGetNewWorldTransformsAndMotionStopsAfterOneFrame) {
  ecs::Registry r;
  const ecs::Entity still = r.create(), moving = r.create();
  for (ecs::Entity e : {still, moving}) {
    r.emplace<Transform>(e);
    r.emplace<WorldTransform>(e);
  }
  update_world_transforms(r);
  r.advance_frame();
  r.write<Transform>(moving).position = {1.0f, 0.0f, 0.0f};
  update_world_transforms(r);
  EXPECT_FALSE(r.changed<WorldTransform>(still));
  EXPECT_TRUE(r.changed<WorldTransform>(moving));
  EXPECT_FLOAT_EQ(r.get<WorldTransform>(moving).world[3].x, 1.0f);
  EXPECT_FLOAT_EQ(r.get<WorldTransform>(moving).prev_world[3].x, 0.0f);  // motion vectors see the move
  r.advance_frame();
  update_world_transforms(r);  // no move this frame: prev catches up
  EXPECT_FLOAT_EQ(r.get<WorldTransform>(moving).prev_world[3].x, 1.0f);
  r.advance_frame();
  update_world_transforms(r);
  EXPECT_FALSE(r.changed<WorldTransform>(moving));  // and then it is left alone
}

TEST(JobExecutor, RunsTheEcsSchedulerOnFibers) {
  jobs::JobScheduler scheduler(jobs::SchedulerConfig{});
  ecs::Registry r;
  for (int i = 0; i < 100; ++i) {
    const ecs::Entity e = r.create();
    r.emplace<Transform>(e, Transform{glm::vec3(float(i), 0.0f, 0.0f)});
    r.emplace<WorldTransform>(e);
  }
  ecs::Scheduler systems;
  add_transform_system(systems);
  std::atomic<int> reader_runs{0};
  systems.add_system("count_lights", ecs::Access().read<LightComponent>(), [&](ecs::SystemContext&) { ++reader_runs; });
  JobExecutor executor(scheduler);
  const jobs::JobStatus status = scheduler.run_main([&] { systems.run_frame(r, executor); });
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(reader_runs.load(), 1);
  float sum = 0.0f;
  r.view<const WorldTransform>().each([&](const WorldTransform& w) { sum += w.world[3].x; });
  EXPECT_FLOAT_EQ(sum, 4950.0f);
}

using testing::VulkanTest;

TEST_F(VulkanTest, ExtractedFrameRendersTheLevel) {
  Level level;
  ExtractionStats stats;
  render::FrameDescription frame = extract_with(2, level, stats);
  frame.ambient = glm::vec3(0.05f);
  render::PipelineCache cache(context(), "");
  render::DeferredRenderer renderer(context(), cache, {320, 180});
  const auto scene = renderer.upload(level.asset);
  const render::FrameStats fs = renderer.render(frame, *scene);
  EXPECT_EQ(fs.draws, frame.opaque.size());
  EXPECT_EQ(fs.lights_submitted, 2u);
  const auto r = testing::check_golden("ecs_box_field", renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}


TEST(Extraction, ShadowListsComeFromTheLightsOwnCullingAndSkipSmallObjects) {
  Level level;
  // A shadow-casting spot light above the box field, looking down at the middle.
  const ecs::Entity spot = level.registry.create();
  Transform t;
  t.position = {0.0f, 6.0f, -3.0f};
  t.rotation = glm::quat_cast(glm::inverse(glm::lookAt(glm::vec3(0.0f), glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(0, 0, -1))));
  level.registry.emplace<Transform>(spot, t);
  level.registry.emplace<WorldTransform>(spot);
  LightComponent l;
  l.light.type = render::LocalLightType::spot;
  l.light.radius = 12.0f;
  l.light.outer_angle = 0.5f;
  l.light.cast_shadows = true;
  level.registry.emplace<LightComponent>(spot, l);
  // Pebbles: tiny boxes right under the light, small in its map and on screen.
  render::MaterialAsset grey;
  const uint32_t pebble_mesh = render::add_box(level.asset, glm::vec3(0.01f), glm::mat4(1.0f), render::add_material(level.asset, grey));
  level.asset.instances.clear();
  level.trees.push_back(render::single_mesh_tree(level.asset, pebble_mesh));
  for (int i = 0; i < 5; ++i) level.spawn_mesh(static_cast<uint32_t>(level.trees.size() - 1), {0.2f * i, 0.01f, -3.0f});
  update_world_transforms(level.registry);

  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  ASSERT_EQ(frame.shadow_lists.size(), 1u);
  const render::LocalLight* shadowed = nullptr;
  for (const render::LocalLight& light : frame.lights)
    if (light.cast_shadows) shadowed = &light;
  ASSERT_NE(shadowed, nullptr);
  EXPECT_EQ(shadowed->shadow_list, 0);
  EXPECT_EQ(stats.shadow_objects_small, 5u);  // the pebbles
  EXPECT_GT(stats.shadow_objects_culled, 50u);  // most of the field is outside the light's cone
  // Brute force over the light's frustum: every big object inside it is in the list.
  const render::Frustum f = render::frustum_from(frame.shadow_lists[0].view_proj[0]);
  uint32_t expected = 0;
  level.registry.view<const WorldTransform, const MeshRenderer>().each([&](const WorldTransform& w, const MeshRenderer& m) {
    if (m.draw_tree == level.trees.size() - 1) return;  // pebble
    const render::DrawTree& tree = level.trees[m.draw_tree];
    const glm::vec4 s = render::bounding_sphere(tree.bounds_min, tree.bounds_max, relative_to(w.world, frame.origin));
    expected += render::sphere_visible(f, glm::vec3(s), s.w) ? 1 : 0;
  });
  EXPECT_EQ(frame.shadow_lists[0].parts.size(), expected);
  EXPECT_EQ(stats.shadow_parts, expected);
}


// A shadow-casting point light of radius 3 at (0, 1.5, -2), among the field's boxes.
void add_shadowed_point(Level& level) {
  const ecs::Entity point = level.registry.create();
  level.registry.emplace<Transform>(point, Transform{glm::vec3(0.0f, 1.5f, -2.0f)});
  level.registry.emplace<WorldTransform>(point);
  LightComponent l;
  l.light.radius = 3.0f;
  l.light.cast_shadows = true;
  level.registry.emplace<LightComponent>(point, l);
  update_world_transforms(level.registry);
}

TEST(Extraction, PointLightShadowListsCullBySphereAndHaveSixFaces) {
  Level level;
  add_shadowed_point(level);
  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  ASSERT_EQ(frame.shadow_lists.size(), 1u);
  EXPECT_EQ(frame.shadow_lists[0].faces, 6u);
  uint32_t expected = 0;  // objects whose bounding sphere meets the light's sphere
  level.registry.view<const WorldTransform, const MeshRenderer>().each([&](const WorldTransform& w, const MeshRenderer& m) {
    const render::DrawTree& tree = level.trees[m.draw_tree];
    const glm::vec4 s = render::bounding_sphere(tree.bounds_min, tree.bounds_max, relative_to(w.world, frame.origin));
    expected += glm::length(glm::vec3(s) - glm::vec3(glm::dvec3(0.0, 1.5, -2.0) - frame.origin)) < s.w + 3.0f ? 1 : 0;
  });
  EXPECT_EQ(frame.shadow_lists[0].parts.size(), expected);
  EXPECT_GT(expected, 4u);
}

// ShadowList::cache_key (the renderer keeps a map while it holds): the same while only the
// camera moves (the frame's matrices all change with it), 0 in the tick a caster moved, and a
// new one once it rests somewhere else. The box just before the moving one is glass (no
// caster, dropped from the list): the key must still name the mover's own transform.
TEST(Extraction, ShadowCacheKeysStayWhileTheCameraMovesAndChangeWhenACasterDoes) {
  Level level;
  render::MaterialAsset glass;
  glass.alpha_blend = true;
  glass.base_color.a = 0.4f;
  const uint32_t glass_box = render::add_box(level.asset, glm::vec3(0.4f), glm::mat4(1.0f), render::add_material(level.asset, glass));
  level.asset.instances.clear();
  level.trees.push_back(render::single_mesh_tree(level.asset, glass_box));
  level.registry.view<const Transform, MeshRenderer>().each([&](const Transform& t, MeshRenderer& m) {
    if (glm::length(glm::vec3(t.position) - glm::vec3(-1.0f, 0.4f, -1.0f)) < 0.01f)
      m.draw_tree = static_cast<uint32_t>(level.trees.size() - 1);
  });
  add_shadowed_point(level);
  update_world_transforms(level.registry);  // nothing moving
  auto key_from = [&](const CameraView& view) {
    ExtractionStats stats;
    const render::FrameDescription frame = extract_with(2, level, stats, 16, true, &view);
    EXPECT_EQ(frame.shadow_lists.size(), 1u);
    return frame.shadow_lists.empty() ? uint64_t(0) : frame.shadow_lists[0].cache_key;
  };
  const uint64_t still = key_from(camera());
  EXPECT_NE(still, 0u);
  CameraView moved_camera = camera();
  moved_camera.world[3] += glm::dvec4(0.37, 0.11, 0.53, 0.0);
  EXPECT_EQ(key_from(moved_camera), still);
  // A box next to the light moves in this tick, then rests.
  ecs::Entity box{};
  int found = 0;
  level.registry.view<const Transform, const MeshRenderer>().each([&](ecs::Entity e, const Transform& t, const MeshRenderer&) {
    if (glm::length(glm::vec3(t.position) - glm::vec3(1.0f, 0.4f, -1.0f)) < 0.01f) box = e, ++found;
  });
  ASSERT_EQ(found, 1);
  level.registry.write<Transform>(box).position += glm::dvec3(0.0, 0.0, -0.25);
  update_world_transforms(level.registry);
  EXPECT_EQ(key_from(camera()), 0u) << "a caster that moved this tick";
  update_world_transforms(level.registry);
  const uint64_t rested = key_from(camera());
  EXPECT_NE(rested, 0u);
  EXPECT_NE(rested, still);
}

TEST(Extraction, SunCascadesGetTheirOwnCullingAndSkipSmallObjects) {
  Level level;
  level.registry.view<SunComponent>().each([](SunComponent& s) {
    s.sun.cast_shadows = true;
    s.sun.cascades.count = 3;
    s.sun.cascades.shadow_distance = 30.0f;
  });
  // Pebbles near the camera (small in every cascade and on screen), and a box far outside
  // every cascade.
  render::MaterialAsset grey;
  const uint32_t mat = render::add_material(level.asset, grey);
  const uint32_t pebble_mesh = render::add_box(level.asset, glm::vec3(0.005f), glm::mat4(1.0f), mat);
  level.asset.instances.clear();
  level.trees.push_back(render::single_mesh_tree(level.asset, pebble_mesh));
  const auto pebble_tree = static_cast<uint32_t>(level.trees.size() - 1);
  for (int i = 0; i < 4; ++i) level.spawn_mesh(pebble_tree, {0.3f * i, 0.005f, 4.0f});
  level.spawn_mesh(1, {300.0f, 0.4f, -300.0f});
  update_world_transforms(level.registry);

  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  ASSERT_EQ(frame.sun_shadow.count, 3u);
  EXPECT_EQ(frame.sun_shadow.sun, 0u);
  // The cascades are the pure function of the view and the sun.
  const render::SunShadow expected_cascades = render::compute_sun_shadow(frame.view, frame.suns[0], 0, frame.origin);
  uint32_t total = 0;
  for (uint32_t c = 0; c < 3; ++c) {
    EXPECT_EQ(frame.sun_shadow.view_proj[c], expected_cascades.view_proj[c]);
    // Brute force: every non-pebble object the cascade can see is in its list, nothing else.
    uint32_t expected = 0;
    level.registry.view<const WorldTransform, const MeshRenderer>().each([&](const WorldTransform& w, const MeshRenderer& m) {
      if (m.draw_tree == pebble_tree) return;
      const render::DrawTree& tree = level.trees[m.draw_tree];
      const glm::vec4 s = render::bounding_sphere(tree.bounds_min, tree.bounds_max, relative_to(w.world, frame.origin));
      expected += render::cascade_caster_visible(frame.sun_shadow.view_proj[c], s) ? 1 : 0;
    });
    EXPECT_EQ(frame.sun_shadow.parts[c].size(), expected) << "cascade " << c;
    EXPECT_GT(expected, 0u);
    total += expected;
  }
  EXPECT_EQ(stats.cascade_parts, total);
  EXPECT_GE(stats.cascade_objects_small, 4u);   // the pebbles, in each cascade that holds them
  EXPECT_GE(stats.cascade_objects_culled, 3u);  // the far box at least, in every cascade
  // The same lists for one worker: deterministic.
  ExtractionStats one_stats;
  const render::FrameDescription one = extract_with(1, level, one_stats);
  for (uint32_t c = 0; c < 3; ++c) {
    ASSERT_EQ(one.sun_shadow.parts[c].size(), frame.sun_shadow.parts[c].size());
    for (std::size_t p = 0; p < one.sun_shadow.parts[c].size(); ++p)
      EXPECT_EQ(one.sun_shadow.parts[c][p].world, frame.sun_shadow.parts[c][p].world);
  }
}

TEST(Extraction, NoCastingSunMeansNoCascades) {
  Level level;
  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  EXPECT_EQ(frame.suns.size(), 1u);
  EXPECT_EQ(frame.sun_shadow.count, 0u);
  EXPECT_EQ(stats.cascade_parts, 0u);
}

TEST(Extraction, DecalsBecomeProjectionBoxesOldestFirstFadedAndCulled) {
  Level level;
  auto spawn_decal = [&](glm::vec3 p, float age, float lifetime) {
    const ecs::Entity e = level.registry.create();
    level.registry.emplace<Transform>(e, Transform{p});
    DecalComponent d;
    d.normal = glm::vec3(0, 1, 0);
    d.size = glm::vec2(0.4f, 0.2f);
    d.depth = 0.1f;
    d.material = 3;
    d.age = age;
    d.lifetime = lifetime;
    level.registry.emplace<DecalComponent>(e, d);
  };
  spawn_decal({0, 0, -2}, 1.0f, 0.0f);    // in view, forever
  spawn_decal({1, 0, -3}, 5.0f, 10.0f);   // in view, older, not fading yet
  spawn_decal({-1, 0, -3}, 9.0f, 10.0f);  // in view, oldest, half faded (last fifth of 10 s)
  spawn_decal({0, 0, 40}, 0.5f, 0.0f);    // behind the camera
  spawn_decal({0, 0, -4}, 10.5f, 10.0f);  // expired: fully faded
  ExtractionStats stats;
  const render::FrameDescription frame = extract_with(2, level, stats);
  ASSERT_EQ(frame.decals.size(), 3u);
  EXPECT_EQ(stats.decals, 3u);
  EXPECT_EQ(stats.decals_culled, 2u);
  EXPECT_EQ(glm::vec3(frame.decals[0].box[3]), glm::vec3(glm::dvec3(-1, 0, -3) - frame.origin));  // oldest first
  EXPECT_NEAR(frame.decals[0].opacity, 0.5f, 1e-5f);
  EXPECT_EQ(glm::vec3(frame.decals[1].box[3]), glm::vec3(glm::dvec3(1, 0, -3) - frame.origin));
  EXPECT_EQ(frame.decals[1].opacity, 1.0f);
  EXPECT_EQ(glm::vec3(frame.decals[2].box[3]), glm::vec3(glm::dvec3(0, 0, -2) - frame.origin));
  EXPECT_EQ(frame.decals[2].material, 3u);
  // The box: +Z along the normal scaled by the depth, X and Y across the surface.
  EXPECT_NEAR(glm::length(glm::vec3(frame.decals[2].box[2])), 0.1f, 1e-6f);
  EXPECT_NEAR(frame.decals[2].box[2].y, 0.1f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::vec3(frame.decals[2].box[0])), 0.4f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::vec3(frame.decals[2].box[1])), 0.2f, 1e-6f);
}

}  // namespace
}  // namespace halogen::gameplay
