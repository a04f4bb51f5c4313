// The fixed timestep, path followers, and display interpolation between ticks.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/decals.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/simulation.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/procedural.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

TEST(FixedTimestep, RunsSixtyTicksPerSecondWhateverTheFrameRate) {
  for (double fps : {24.0, 30.0, 59.0, 144.0, 300.0}) {
    FixedTimestep clock;
    uint64_t ticks = 0;
    for (int frame = 0; frame < int(fps * 10.0); ++frame) ticks += clock.advance(1.0 / fps);
    EXPECT_NEAR(double(ticks), 600.0, 1.0) << fps << " fps";
    EXPECT_GE(clock.alpha(), 0.0f);
    EXPECT_LE(clock.alpha(), 1.0f);
  }
}

TEST(FixedTimestep, AlphaIsTheFractionOfATickAndAStallIsCapped) {
  FixedTimestep clock(0.01, 5);
  EXPECT_EQ(clock.advance(0.025), 2u);
  EXPECT_NEAR(clock.alpha(), 0.5f, 1e-5f);
  EXPECT_EQ(clock.advance(10.0), 5u);  // a 10 s stall: five ticks, then on
  EXPECT_EQ(clock.alpha(), 0.0f);
  EXPECT_EQ(clock.advance(-3.0), 0u);  // a clock going backwards adds nothing
}

TEST(PathFollower, WalksThePolylineAtItsSpeedFacingTheWayItGoes) {
  ecs::Registry r;
  const ecs::Entity e = r.create();
  r.emplace<Transform>(e);
  PathFollower f;
  f.points = {{0, 0, 0}, {10, 0, 0}, {10, 0, -10}};
  f.speed = 2.0f;
  f.loop = false;
  r.emplace<PathFollower>(e, f);
  for (int i = 0; i < 60 * 3; ++i) update_path_followers(r, 1.0f / 60.0f);  // 3 s: 6 m
  const Transform& t = r.get<Transform>(e);
  EXPECT_NEAR(t.position.x, 6.0f, 1e-3f);
  EXPECT_NEAR(t.position.z, 0.0f, 1e-4f);
  // Facing +X: local -Z maps to +X.
  const glm::vec3 forward = t.rotation * glm::vec3(0, 0, -1);
  EXPECT_NEAR(forward.x, 1.0f, 1e-4f);
  for (int i = 0; i < 60 * 4; ++i) update_path_followers(r, 1.0f / 60.0f);  // 14 m: 4 m down the second leg
  EXPECT_NEAR(r.get<Transform>(e).position.x, 10.0f, 1e-3f);
  EXPECT_NEAR(r.get<Transform>(e).position.z, -4.0f, 1e-3f);
  for (int i = 0; i < 60 * 5; ++i) update_path_followers(r, 1.0f / 60.0f);  // 24 m: ping-pong, back 4 m
  EXPECT_NEAR(r.get<Transform>(e).position.x, 10.0f, 1e-3f);
  EXPECT_NEAR(r.get<Transform>(e).position.z, -6.0f, 1e-3f);
}

TEST(Decals, ExpireAtTheirLifetimeAndTheCapKeepsExactlyTheNewest) {
  ecs::Registry r;
  std::vector<ecs::Entity> spawned;
  DecalSettings settings;
  settings.max_live = 8;
  // One decal per tick for 20 ticks (forever-lived), plus one that lives 0.05 s.
  const ecs::Entity brief = r.create();
  r.emplace<DecalComponent>(brief, DecalComponent{.lifetime = 0.05f});
  for (int t = 0; t < 20; ++t) {
    const ecs::Entity e = r.create();
    r.emplace<DecalComponent>(e);
    spawned.push_back(e);
    update_decals(r, 1.0f / 60.0f, settings);
  }
  EXPECT_FALSE(r.valid(brief)) << "a decal outlived its lifetime";
  std::size_t live = 0;
  r.view<const DecalComponent>().each([&](const DecalComponent&) { ++live; });
  EXPECT_EQ(live, 8u);
  for (std::size_t i = 0; i < spawned.size(); ++i)
    EXPECT_EQ(r.valid(spawned[i]), i >= spawned.size() - 8) << "decal " << i;
}

TEST(Interpolation, MovingObjectsAndLightsAreDrawnBetweenTheLastTwoTicks) {
  render::SceneAsset asset;
  const uint32_t mesh = render::add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), render::add_material(asset, {}));
  std::vector<render::DrawTree> trees{render::single_mesh_tree(asset, mesh)};
  ecs::Registry r;
  const ecs::Entity box = r.create();
  r.emplace<Transform>(box, Transform{glm::vec3(0, 0, -5)});
  r.emplace<WorldTransform>(box);
  r.emplace<MeshRenderer>(box, MeshRenderer{0});
  const ecs::Entity lamp = r.create();
  r.emplace<Transform>(lamp, Transform{glm::vec3(0, 2, -5)});
  r.emplace<WorldTransform>(lamp);
  r.emplace<LightComponent>(lamp);
  update_world_transforms(r);
  r.advance_frame();
  r.write<Transform>(box).position.x = 1.0f;  // one tick: x 0 -> 1
  r.write<Transform>(lamp).position.x = 2.0f;
  update_world_transforms(r);

  jobs::JobScheduler scheduler(jobs::SchedulerConfig{});
  FrameExtractor extractor;
  render::FrameDescription frame;
  ExtractionStats stats;
  CameraView camera;
  camera.tick_alpha = 0.25f;
  ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, r, trees, camera, frame, stats); }).ok());
  ASSERT_EQ(frame.opaque.size(), 1u);
  EXPECT_NEAR(frame.opaque[0].world[3].x, 0.25f, 1e-6f);
  EXPECT_NEAR(frame.opaque[0].prev_world[3].x, -0.75f, 1e-6f);  // one tick earlier
  ASSERT_EQ(frame.lights.size(), 1u);
  EXPECT_NEAR(frame.lights[0].position.x, 0.5f, 1e-6f);
  camera.tick_alpha = 1.0f;  // the latest tick exactly
  ASSERT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, r, trees, camera, frame, stats); }).ok());
  EXPECT_EQ(frame.opaque[0].world[3].x, 1.0f);
  EXPECT_EQ(frame.opaque[0].prev_world[3].x, 0.0f);
}

}  // namespace
}  // namespace halogen::gameplay
