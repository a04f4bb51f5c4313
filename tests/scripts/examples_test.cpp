// The example scripts in scripts/lua/ do what their headers claim, and the script system runs
// through the ECS scheduler on the fiber job system beside the other gameplay systems.
#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "halogen/gameplay/job_executor.h"
#include "halogen/spu_jobs/scheduler.h"
#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::DecalComponent;
using gameplay::Transform;
using testing::example;
using testing::expect_no_errors;
using testing::ScriptWorld;

// Where a spot points: its transform's -Z.
glm::vec3 direction(const ScriptWorld& w, ecs::Entity e) {
  return w.registry.get<Transform>(e).rotation * glm::vec3(0, 0, -1);
}
float yaw_degrees(glm::vec3 d) { return glm::degrees(std::atan2(-d.x, -d.z)); }
float wrap(float degrees) { return std::remainder(degrees, 360.0f); }

TEST(ExampleScripts, AlarmTurnsItsSpotLightsRedAndSweepsThemRoundTheVerticalAxis) {
  ScriptWorld w;
  w.host().set_step(0.1);
  const ecs::Entity beacon = w.light("beacon", render::LocalLightType::spot);
  const ecs::Entity second = w.light("beacon_b", render::LocalLightType::spot);
  const ecs::Entity lamp = w.light("beacon_b", render::LocalLightType::point);  // same name, not a spot
  w.attach(beacon, example("alarm.lua"), {{"lights", "beacon_b"}, {"speed", "90"}, {"pitch", "-30"}});
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.light_of(beacon).light.color, glm::vec3(1.0f, 0.05f, 0.02f));
  EXPECT_EQ(w.light_of(second).light.color, glm::vec3(1.0f, 0.05f, 0.02f));
  EXPECT_EQ(w.light_of(lamp).light.color, glm::vec3(1.0f));
  EXPECT_EQ(w.registry.get<Transform>(lamp).rotation, glm::quat(1, 0, 0, 0));

  float previous = yaw_degrees(direction(w, beacon));
  for (int t = 0; t < 30; ++t) {
    w.tick();
    const glm::vec3 d = direction(w, beacon);
    // 90 degrees per second at 0.1 s per tick: 9 degrees a tick, always tilted 30 degrees down.
    EXPECT_NEAR(wrap(yaw_degrees(d) - previous), 9.0f, 1e-3f) << "tick " << t;
    EXPECT_NEAR(d.y, std::sin(glm::radians(-30.0f)), 1e-5f);
    // The second spot sweeps half a turn behind.
    EXPECT_NEAR(std::abs(wrap(yaw_degrees(direction(w, second)) - yaw_degrees(d))), 180.0f, 1e-3f);
    previous = yaw_degrees(d);
  }
  // The transform system saw every write: the world matrix follows the rotation.
  EXPECT_EQ(w.registry.get<gameplay::WorldTransform>(beacon).world, gameplay::to_matrix(w.registry.get<Transform>(beacon)));
}

TEST(ExampleScripts, FlickerHumsWithinItsRangeAndDropsOutNowAndThen) {
  ScriptWorld w;
  const ecs::Entity tube = w.light("tube", render::LocalLightType::point);
  w.registry.write<gameplay::LightComponent>(tube).light.intensity = 2.0f;
  w.attach(tube, example("flicker.lua"));
  int dark = 0, distinct = 0;
  float last = 0.0f;
  bool relit_after_dark = false, was_dark = false;
  for (int t = 0; t < 1200; ++t) {
    w.tick();
    const gameplay::LightComponent& l = w.light_of(tube);
    if (!l.enabled) {
      ++dark;
      was_dark = true;
      continue;
    }
    if (was_dark) relit_after_dark = true;
    was_dark = false;
    EXPECT_GE(l.light.intensity, 2.0f * 0.85f - 1e-5f);
    EXPECT_LE(l.light.intensity, 2.0f + 1e-5f);
    if (l.light.intensity != last) ++distinct;
    last = l.light.intensity;
  }
  expect_no_errors(w.host());
  EXPECT_GT(dark, 0);
  EXPECT_LT(dark, 600);
  EXPECT_TRUE(relit_after_dark);
  EXPECT_GT(distinct, 500);
}

TEST(ExampleScripts, LightSwitchTogglesItsNamedLightsOnUse) {
  ScriptWorld w;
  const ecs::Entity sw = w.entity("switch");
  const ecs::Entity a = w.light("hall", render::LocalLightType::point);
  const ecs::Entity b = w.light("hall", render::LocalLightType::spot);
  const ecs::Entity c = w.light("kitchen", render::LocalLightType::point);
  const ecs::Entity d = w.light("cellar", render::LocalLightType::point);
  w.attach(sw, example("light_switch.lua"), {{"lights", "hall, kitchen"}});
  const ecs::Entity player = w.entity("player");
  auto use = [&](ecs::Entity what) {
    gameplay::Event e;
    e.name = "use";
    e.entity = what;
    e.source = player;
    w.events.raise(e);
  };
  w.tick();
  use(sw);
  w.tick();
  expect_no_errors(w.host());
  for (ecs::Entity l : {a, b, c}) EXPECT_FALSE(w.light_of(l).enabled);
  EXPECT_TRUE(w.light_of(d).enabled);
  // It told everyone, next tick.
  w.tick();
  ASSERT_EQ(w.events.current().size(), 1u);
  EXPECT_EQ(w.events.current()[0].name, "switched");
  EXPECT_EQ(w.events.current()[0].entity, sw);
  EXPECT_EQ(w.events.current()[0].source, player);
  EXPECT_EQ(w.events.current()[0].value, 0.0);

  use(player);  // using something else does nothing
  w.tick(2);
  for (ecs::Entity l : {a, b, c}) EXPECT_FALSE(w.light_of(l).enabled);
  use(sw);
  w.tick();
  for (ecs::Entity l : {a, b, c}) EXPECT_TRUE(w.light_of(l).enabled);
  expect_no_errors(w.host());
}

TEST(ExampleScripts, DecalSprayPutsDecalsOnItsWallOnATimerAndWhereShotsHit) {
  ScriptWorld w;
  w.host().set_step(0.1);
  Transform at;
  at.position = glm::vec3(2, 1.5f, -4);
  const ecs::Entity wall = w.entity("wall");
  const ecs::Entity spray = w.entity("spray", at);
  const ecs::Entity other = w.entity("crate");
  w.attach(spray, example("decal_spray.lua"),
           {{"wall", "wall"}, {"interval", "0.5"}, {"spread", "1"}, {"lifetime", "8"}, {"size", "0.3"}, {"material", "2"}});
  w.tick(11);  // t = 1.1: timers at 0.6 and 1.1
  expect_no_errors(w.host());
  ASSERT_EQ(w.registry.size<DecalComponent>(), 2u);
  w.registry.view<const DecalComponent, const Transform>().each([&](const DecalComponent& d, const Transform& t) {
    EXPECT_EQ(d.lifetime, 8.0f);
    EXPECT_EQ(d.material, 2u);
    EXPECT_EQ(d.size, glm::vec2(0.3f));
    EXPECT_EQ(d.normal, glm::vec3(0, 0, 1));
    EXPECT_EQ(t.position.z, -4.0f);  // on the wall's plane through the sprayer
    EXPECT_LE(std::abs(t.position.x - 2.0f), 1.0f);
    EXPECT_LE(std::abs(t.position.y - 1.5f), 1.0f);
  });

  gameplay::Event hit;
  hit.name = "hit";
  hit.entity = wall;
  hit.position = glm::vec3(5, 6, 7);
  hit.normal = glm::vec3(1, 0, 0);
  w.events.raise(hit);
  hit.entity = other;  // not the wall: no decal
  w.events.raise(hit);
  w.tick();
  expect_no_errors(w.host());
  ASSERT_EQ(w.registry.size<DecalComponent>(), 3u);
  int at_hit = 0;
  w.registry.view<const DecalComponent, const Transform>().each([&](const DecalComponent& d, const Transform& t) {
    if (t.position == glm::dvec3(5, 6, 7) && d.normal == glm::vec3(1, 0, 0)) ++at_hit;
  });
  EXPECT_EQ(at_hit, 1);
}

// The bench's level: every example script at once, many instances, no errors.
TEST(ExampleScripts, AllExamplesRunTogetherForAThousandTicksWithoutErrors) {
  ScriptWorld w;
  for (int i = 0; i < 20; ++i) w.attach(w.light("alarm" + std::to_string(i), render::LocalLightType::spot), example("alarm.lua"));
  for (int i = 0; i < 50; ++i) w.attach(w.light("tube" + std::to_string(i), render::LocalLightType::point), example("flicker.lua"));
  const ecs::Entity sw = w.entity("switch");
  w.attach(sw, example("light_switch.lua"), {{"lights", "tube0,tube1"}});
  w.attach(w.entity("spray"), example("decal_spray.lua"), {{"interval", "0.25"}});
  for (int t = 0; t < 1000; ++t) {
    if (t % 100 == 0) {
      gameplay::Event use;
      use.name = "use";
      use.entity = sw;
      w.events.raise(use);
    }
    w.tick();
  }
  expect_no_errors(w.host());
  EXPECT_EQ(w.host().scripts().size(), 72u);
  for (const ScriptStatus& s : w.host().scripts()) EXPECT_TRUE(s.enabled) << s.path;
  EXPECT_GT(w.registry.size<DecalComponent>(), 60u);
}

TEST(ScriptSystem, RunsThroughTheSchedulerOnTheFiberJobSystemOrderedBeforeTheTransformSystem) {
  ScriptWorld w;
  const ecs::Entity beacon = w.light("beacon", render::LocalLightType::spot);
  w.attach(beacon, example("alarm.lua"));
  // The graph: update_world_transforms waits for the scripts, in a stage after theirs (the sync
  // point that lands their spawns and links first, as in the sandbox's Game).
  const ecs::FrameGraph& graph = w.scheduler.graph();
  ASSERT_EQ(graph.nodes.size(), 2u);
  EXPECT_EQ(graph.nodes[0].stage, 0u);
  EXPECT_EQ(graph.nodes[1].stage, 1u);

  jobs::JobScheduler jobs(jobs::SchedulerConfig{.threads = 2});
  gameplay::JobExecutor executor(jobs);
  for (int t = 0; t < 10; ++t) {
    const jobs::JobStatus status = jobs.run_main([&] {
      w.events.advance();
      w.scheduler.run_frame(w.registry, executor);
    });
    ASSERT_TRUE(status.ok()) << status.message;
    w.registry.advance_frame();
  }
  expect_no_errors(w.host());
  EXPECT_EQ(w.host().ticks(), 10u);
  EXPECT_EQ(w.registry.get<gameplay::WorldTransform>(beacon).world, gameplay::to_matrix(w.registry.get<Transform>(beacon)));
  EXPECT_NE(w.registry.get<Transform>(beacon).rotation, glm::quat(1, 0, 0, 0));
}

}  // namespace
}  // namespace halogen::scripts
