// The halogen.* bindings, one behaviour each: entities (find, spawn, destroy, stale handles,
// the handle encoding), transforms, lights, decals, events, log, params, self and run order.
#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::DecalComponent;
using gameplay::LightComponent;
using gameplay::NameComponent;
using gameplay::Transform;
using testing::expect_no_errors;
using testing::handle;
using testing::ScriptWorld;
using testing::TempDir;

TEST(ScriptApi, FindReturnsTheFirstEntityWithTheNameAndNilForAnUnknownOne) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity door = w.entity("door");
  w.entity("door");
  const std::string path = dir.write("find.lua", R"(
    function on_spawn()
      halogen.log("door", halogen.find("door"))
      halogen.log("none", tostring(halogen.find("nothing")))
      halogen.log("count", #halogen.find_all("door"))
      halogen.log("name", halogen.name(halogen.find("door")))
    end)");
  w.host().add_level_script(path);
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("door ").at(0), "[" + path + "] door " + std::to_string(handle(door)));
  EXPECT_EQ(w.logged("none").at(0).substr(w.logged("none").at(0).find("none")), "none nil");
  EXPECT_NE(w.logged("count 2").size(), 0u);
  EXPECT_NE(w.logged("name door").size(), 0u);
}

TEST(ScriptApi, EntityHandlesEncodeIndexAndGenerationLosslessly) {
  TempDir dir;
  ScriptWorld w;
  // Recycle a slot so the entity has a generation above 1.
  const ecs::Entity first = w.registry.create();
  w.registry.destroy(first);
  const ecs::Entity target = w.entity("target");
  ASSERT_EQ(target.index, first.index);
  ASSERT_GT(target.generation, first.generation);
  w.host().add_level_script(dir.write("handles.lua", R"(
    function on_spawn()
      local e = halogen.find("target")
      halogen.log("index", e & 0xffffffff, "generation", e >> 32)
      halogen.raise("echo", { entity = e })
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("index").size(), 1u);
  EXPECT_NE(w.logged("index " + std::to_string(target.index) + " generation " + std::to_string(target.generation)).size(), 0u);
  // The echo raised in tick 1 was current in tick 2 and still is until the next advance.
  ASSERT_EQ(w.events.current().size(), 1u);
  EXPECT_EQ(w.events.current()[0].entity, target);
}

TEST(ScriptApi, SpawnedEntityIsUsableAtOnceAndGetsItsComponentsAtTheEndOfTheTick) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("spawn.lua", R"(
    function on_spawn()
      lamp = halogen.spawn({ name = "lamp", position = { x = 1, y = 2, z = 3 }, euler = { x = 0, y = 90, z = 0 },
                             scale = 2, light = { type = "spot", intensity = 4, radius = 6 } })
      local p = halogen.get_position(lamp)
      halogen.log("same tick", p.x, p.y, p.z, halogen.get_light(lamp).intensity, halogen.find("lamp") == lamp)
      halogen.set_light(lamp, { intensity = 5 })
      halogen.set_position(lamp, { y = 7 })
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("same tick 1.0 2.0 3.0 4.0 true").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  ecs::Entity lamp = ecs::null_entity;
  w.registry.view<const NameComponent>().each([&](ecs::Entity e, const NameComponent& n) {
    if (n.name == "lamp") lamp = e;
  });
  ASSERT_FALSE(is_null(lamp));
  EXPECT_FALSE(w.registry.has<SpawnReserve>(lamp));
  const Transform& t = w.registry.get<Transform>(lamp);
  EXPECT_EQ(t.position, glm::dvec3(1, 7, 3));
  EXPECT_EQ(t.scale, glm::vec3(2));
  EXPECT_NEAR(glm::dot(t.rotation, glm::quat(glm::radians(glm::vec3(0, 90, 0)))), 1.0f, 1e-6f);
  EXPECT_TRUE(w.registry.has<gameplay::WorldTransform>(lamp));
  EXPECT_EQ(w.registry.get<gameplay::WorldTransform>(lamp).world, gameplay::to_matrix(t));
  EXPECT_EQ(w.light_of(lamp).light.type, render::LocalLightType::spot);
  EXPECT_EQ(w.light_of(lamp).light.intensity, 5.0f);
  EXPECT_EQ(w.light_of(lamp).light.radius, 6.0f);
  // The reserve was topped up: the next tick can spawn as many again.
  EXPECT_EQ(w.registry.size<SpawnReserve>(), ScriptConfig{}.spawn_reserve);
}

TEST(ScriptApi, SpawnsBeyondTheReserveOfOneTickAreLuaErrors) {
  TempDir dir;
  ScriptConfig config;
  config.spawn_reserve = 4;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("many.lua", R"(
    function on_update()
      for i = 1, 3 do halogen.spawn() end
    end)"));
  w.tick(3);  // 3 per tick fit in a reserve of 4 topped up every tick
  expect_no_errors(w.host());
  EXPECT_EQ(w.registry.size<Transform>(), 9u);
  w.host().add_level_script(dir.write("more.lua", "function on_update() halogen.spawn() halogen.spawn() end"));
  w.tick();
  ASSERT_EQ(w.host().errors().size(), 1u);
  EXPECT_NE(w.host().errors()[0].message.find("more than 4 spawns in one tick"), std::string::npos);
}

TEST(ScriptApi, DestroyRemovesTheEntityAtTheEndOfTheTickAndItIsStaleAtOnce) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity crate = w.entity("crate");
  w.registry.emplace<ScriptDestroyable>(crate);  // the level's mark: scripts may destroy it
  w.host().add_level_script(dir.write("destroy.lua", R"(
    function on_spawn()
      local crate = halogen.find("crate")
      halogen.destroy(crate)
      halogen.log("exists", halogen.exists(crate), tostring(halogen.find("crate")))
      local ok, err = pcall(halogen.get_position, crate)
      halogen.log("after destroy", ok, err)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_FALSE(w.registry.valid(crate));
  EXPECT_EQ(w.logged("exists false nil").size(), 1u);
  const std::string stale = "halogen.get_position: " + ecs::to_string(crate) + " is stale";
  EXPECT_EQ(w.logged(stale).size(), 1u) << (w.logged("after").empty() ? "" : w.logged("after")[0]);
}

TEST(ScriptApi, AStaleHandleIsALuaErrorNamingTheEntityNeverACrash) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity crate = w.entity("crate");
  const std::string path = dir.write("stale.lua", R"(
    crate = nil
    function on_spawn() crate = halogen.find("crate") end
    function on_update()
      halogen.set_position(crate, { x = 1 })
    end)");
  w.host().add_level_script(path);
  w.tick();
  expect_no_errors(w.host());
  w.registry.destroy(crate);
  w.registry.create();  // the slot may be reused: the handle must still be refused
  w.tick();
  ASSERT_EQ(w.host().errors().size(), 1u);
  const ScriptError& e = w.host().errors()[0];
  EXPECT_EQ(e.kind, ErrorKind::runtime);
  EXPECT_EQ(e.hook, "on_update");
  EXPECT_EQ(e.line, 5);
  EXPECT_NE(e.message.find("halogen.set_position: " + ecs::to_string(crate) + " is stale"), std::string::npos) << e.message;
  EXPECT_FALSE(w.host().level_script_enabled(0));
}

TEST(ScriptApi, TransformRoundTripsPositionQuaternionEulerAndScale) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity box = w.entity("box");
  w.attach(box, dir.write("transform.lua", R"(
    function on_spawn()
      halogen.set_position(self, { 1, 2, 3 })
      halogen.set_scale(self, { x = 1, y = 2, z = 3 })
      halogen.set_rotation(self, { x = 0, y = 0, z = 0.7071068, w = 0.7071068 })
      local t = halogen.get_transform(self)
      halogen.log("quat", string.format("%.4f %.4f", t.rotation.z, t.rotation.w), t.scale.y, t.position.z)
    end
    function on_update()
      halogen.set_euler(self, { x = 10, y = 20, z = 30 })
      local e = halogen.get_euler(self)
      halogen.log("euler", string.format("%.3f %.3f %.3f", e.x, e.y, e.z))
      halogen.set_transform(self, { position = { x = -1 }, scale = 0.5 })
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("quat 0.7071 0.7071 2.0 3.0").size(), 1u);
  EXPECT_EQ(w.logged("euler 10.000 20.000 30.000").size(), 1u);
  const Transform& t = w.registry.get<Transform>(box);
  EXPECT_EQ(t.position, glm::dvec3(-1, 2, 3));
  EXPECT_EQ(t.scale, glm::vec3(0.5f));
  // Euler degrees mean glm::quat(radians(euler)): R = Rz(roll) Ry(yaw) Rx(pitch).
  const glm::quat expected = glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 0, 1)) *
                             glm::angleAxis(glm::radians(20.0f), glm::vec3(0, 1, 0)) *
                             glm::angleAxis(glm::radians(10.0f), glm::vec3(1, 0, 0));
  EXPECT_NEAR(std::abs(glm::dot(t.rotation, expected)), 1.0f, 1e-6f);
  // The transform system saw the write.
  EXPECT_EQ(w.registry.get<gameplay::WorldTransform>(box).world, gameplay::to_matrix(t));
}

TEST(ScriptApi, SmallAccessorsAnswerAsDocumented) {
  TempDir dir;
  ScriptWorld w;
  w.host().set_step(0.5);
  Transform t;
  t.scale = glm::vec3(1, 2, 3);
  t.rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  const ecs::Entity box = w.entity("box", t);
  w.attach(box, dir.write("small.lua", R"(
    function on_update()
      local s, q = halogen.get_scale(self), halogen.get_rotation(self)
      halogen.log("small", halogen.describe(self), s.x, s.y, s.z, string.format("%.4f %.4f", q.y, q.w),
                  halogen.exists(self), halogen.exists(nil), halogen.exists("box"), halogen.exists(self + 1),
                  halogen.time(), halogen.tick(), halogen.has_light(self))
      local ok, err = pcall(halogen.get_position, "box")
      halogen.log("not a handle", err)
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  const std::string expected = "small " + ecs::to_string(box) + " 1.0 2.0 3.0 0.7071 0.7071 true false false false 1.0 2 false";
  EXPECT_EQ(w.logged(expected).size(), 1u) << (w.log.size() > 2 ? w.log[2] : "");
  EXPECT_EQ(w.logged("argument 1 must be an entity (got string)").size(), 2u);
}

TEST(ScriptApi, LightFieldsRoundTripWithAnglesInDegrees) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("light.lua", R"(
    function on_spawn()
      halogen.set_light(self, { type = "spot", color = { r = 1, g = 0.5, b = 0.25 }, intensity = 3, radius = 9,
                                inner_angle = 15, outer_angle = 30, cast_shadows = true, enabled = false })
      local l = halogen.get_light(self)
      halogen.log("light", l.type, l.color.g, l.intensity, l.radius, string.format("%.2f %.2f", l.inner_angle, l.outer_angle),
                  l.cast_shadows, l.enabled, halogen.has_light(self))
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("light spot 0.5 3.0 9.0 15.00 30.00 true false true").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  const LightComponent& l = w.light_of(lamp);
  EXPECT_EQ(l.light.type, render::LocalLightType::spot);
  EXPECT_EQ(l.light.color, glm::vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(l.light.intensity, 3.0f);
  EXPECT_EQ(l.light.radius, 9.0f);
  EXPECT_FLOAT_EQ(l.light.inner_angle, glm::radians(15.0f));
  EXPECT_FLOAT_EQ(l.light.outer_angle, glm::radians(30.0f));
  EXPECT_TRUE(l.light.cast_shadows);
  EXPECT_FALSE(l.enabled);
}

TEST(ScriptApi, SetLightWithAWrongFieldChangesNothingAndNamesTheField) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("typo.lua", R"(
    function on_spawn()
      local ok, err = pcall(halogen.set_light, self, { intensity = 7, intensty = 2 })
      halogen.log("typo", ok, err)
      ok, err = pcall(halogen.set_light, self, { intensity = 7, enabled = "yes" })
      halogen.log("type", ok, err)
      ok, err = pcall(halogen.get_light, halogen.find("bare"))
      halogen.log("bare", ok, err)
    end)"));
  w.entity("bare");
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("unknown field 'intensty'").size(), 1u);
  EXPECT_EQ(w.logged("enabled must be a boolean").size(), 1u);
  EXPECT_EQ(w.logged("has no light").size(), 1u);
  EXPECT_EQ(w.light_of(lamp).light.intensity, 1.0f);
}

// NaN and infinities stop at the boundary (docs/STABILITY.md "Non-finite input"): a script
// putting one into a light or a transform gets an error naming the function and the field, and
// the component keeps its value.
TEST(ScriptApi, NonFiniteNumbersAreRefusedAtTheBoundaryAndChangeNothing) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("nan.lua", R"(
    function on_spawn()
      local nan, inf = 0 / 0, math.huge
      local ok, err = pcall(halogen.set_position, self, { x = nan })
      halogen.log("position", ok, err)
      ok, err = pcall(halogen.set_light, self, { intensity = inf })
      halogen.log("intensity", ok, err)
      ok, err = pcall(halogen.set_light, self, { color = { r = 1, g = nan, b = 1 } })
      halogen.log("colour", ok, err)
      ok, err = pcall(halogen.set_light, self, { radius = 1e300 })
      halogen.log("radius", ok, err)
      ok, err = pcall(halogen.set_position, self, { x = 1, y = 1e12, z = 0 })
      halogen.log("far", ok, err)
    end)"));
  const glm::dvec3 before = w.registry.get<Transform>(lamp).position;
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("halogen.set_position: position.x is not a finite number").size(), 1u);
  EXPECT_EQ(w.logged("halogen.set_light: intensity is not a finite number").size(), 1u);
  EXPECT_EQ(w.logged("halogen.set_light: color.g is not a finite number").size(), 1u);
  EXPECT_EQ(w.logged("halogen.set_light: radius is not a finite number").size(), 1u) << "1e300 overflows a float";
  EXPECT_EQ(w.logged("halogen.set_position: position.y is out of range (1000000000000.0; the limit is 1000000000.0)").size(), 1u)
      << "positions are doubles, but a trillion metres is absurd";
  EXPECT_EQ(w.registry.get<Transform>(lamp).position, before);
  EXPECT_EQ(w.light_of(lamp).light.intensity, 1.0f);
  EXPECT_TRUE(std::isfinite(w.light_of(lamp).light.color.g));
}

TEST(ScriptApi, SpawnDecalCreatesTransformAndDecalComponentWithLifetime) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("decal.lua", R"(
    function on_spawn()
      d = halogen.spawn_decal({ position = { x = 1, y = 2, z = 3 }, normal = { x = 0, y = 0, z = 2 }, size = { 0.5, 0.25 },
                                depth = 0.2, material = 3, lifetime = 12, name = "scorch" })
      local g = halogen.get_decal(d)
      halogen.log("decal", g.normal.z, g.size.y, g.material, g.lifetime, g.age)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("decal 1.0 0.25 3 12.0 0.0").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  ASSERT_EQ(w.registry.size<DecalComponent>(), 1u);
  w.registry.view<const DecalComponent, const Transform, const NameComponent>().each(
      [&](const DecalComponent& d, const Transform& t, const NameComponent& n) {
        EXPECT_EQ(n.name, "scorch");
        EXPECT_EQ(t.position, glm::dvec3(1, 2, 3));
        EXPECT_EQ(d.normal, glm::vec3(0, 0, 1));
        EXPECT_EQ(d.size, glm::vec2(0.5f, 0.25f));
        EXPECT_EQ(d.depth, 0.2f);
        EXPECT_EQ(d.material, 3u);
        EXPECT_EQ(d.lifetime, 12.0f);
        EXPECT_EQ(d.age, 0.0f);
      });
}

TEST(ScriptApi, SetDecalChangesASpawnedDecalWholeOrNotAtAllAndDestroyRemovesIt) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity painted = w.entity("painted");  // the level's decal: scripts leave it alone
  w.registry.emplace<DecalComponent>(painted);
  w.host().add_level_script(dir.write("decal.lua", R"(
    function on_spawn()
      d = halogen.spawn_decal({ position = { 1, 2, 3 }, size = 0.5, material = 1, lifetime = 10 })
    end
    function on_update(dt)
      if halogen.tick() == 2 then
        halogen.set_decal(d, { position = { 4, 5, 6 }, size = { 2, 1 }, material = 2, normal = { 1, 0, 0 } })
        local ok, err = pcall(halogen.set_decal, d, { size = 3, normal = { 0, 0, 0 } })
        halogen.log("zero", ok, err)
        ok, err = pcall(halogen.set_decal, halogen.find("painted"), { size = 3 })
        halogen.log("level", ok, err)
        local g = halogen.get_decal(d)
        halogen.log("now", g.size.x, g.size.y, g.material, g.normal.x, g.lifetime)
      elseif halogen.tick() == 3 then
        halogen.destroy(d)
      end
    end)"));
  w.tick();
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("now 2.0 1.0 2 1.0 10.0").size(), 1u) << (w.log.empty() ? "" : w.log.back());
  EXPECT_EQ(w.logged("zero false halogen.set_decal: normal must be a non-zero vector").size(), 1u);
  const std::string painted_text = "entity(" + std::to_string(painted.index) + "v" + std::to_string(painted.generation) + ")";
  EXPECT_EQ(w.logged("level false halogen.set_decal: " + painted_text +
                     " is the level's (scripts change only the decals they spawned)").size(), 1u)
      << (w.logged("level").empty() ? "" : w.logged("level")[0]);
  std::size_t spawned = 0;
  w.registry.view<const DecalComponent, const Transform>().each([&](ecs::Entity e, const DecalComponent& d, const Transform& t) {
    if (e == painted) return;
    ++spawned;
    EXPECT_EQ(t.position, glm::dvec3(4, 5, 6));
    EXPECT_EQ(d.size, glm::vec2(2.0f, 1.0f));  // the failed call changed nothing
    EXPECT_EQ(d.material, 2u);
  });
  EXPECT_EQ(spawned, 1u);
  EXPECT_EQ(w.registry.get<DecalComponent>(painted).size, glm::vec2(0.5f));
  w.tick();
  w.tick();
  EXPECT_EQ(w.registry.size<DecalComponent>(), 1u);  // the spawned one destroyed, the level's kept
}

TEST(ScriptApi, RaisedEventsReachEveryOnEventNextTickWithAllFields) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity wall = w.entity("wall");
  const ecs::Entity gun = w.entity("gun");
  w.attach(gun, dir.write("raise.lua", R"(
    function on_spawn()
      halogen.raise("hit", { entity = halogen.find("wall"), position = { 1, 2, 3 }, normal = { x = 0, y = 1, z = 0 },
                             value = 25, text = "bullet" })
    end)"));
  w.host().add_level_script(dir.write("listen.lua", R"(
    function on_event(name, e)
      halogen.log("event", name, e.entity, e.source, e.position.x, e.position.z, e.normal.y, e.value, e.text, halogen.tick())
    end)"));
  w.tick();
  EXPECT_TRUE(w.logged("event").empty());  // raised during tick 1: current in tick 2
  // Game code raises into the same queue.
  gameplay::Event use;
  use.name = "use";
  w.events.raise(use);
  w.tick();
  expect_no_errors(w.host());
  const std::string expected = "event hit " + std::to_string(handle(wall)) + " " + std::to_string(handle(gun)) +
                               " 1.0 3.0 1.0 25.0 bullet 2";
  EXPECT_EQ(w.logged(expected).size(), 1u) << (w.logged("event").empty() ? "" : w.logged("event")[0]);
  EXPECT_EQ(w.logged("event use nil nil 0.0 0.0 0.0 0.0  2").size(), 1u);
}

TEST(ScriptApi, LogAndPrintGoToTheSinkPrefixedWithTheScriptPath) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("log.lua", R"(
    function on_spawn() halogen.log("a", 1, true, nil) print("b", 2.5) end)");
  w.host().add_level_script(path);
  w.tick();
  ASSERT_EQ(w.log.size(), 2u);
  EXPECT_EQ(w.log[0], "[" + path + "] a 1 true nil");
  EXPECT_EQ(w.log[1], "[" + path + "] b 2.5");
}

TEST(ScriptApi, SelfIsTheEntityForEntityScriptsAndNilForLevelScripts) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("self.lua", R"(
    function on_spawn() halogen.log("self", tostring(self), params.mode or "-") end)");
  const ecs::Entity a = w.entity("a");
  w.attach(a, path, {{"mode", "entity"}});
  w.host().add_level_script(path, {{"mode", "level"}});
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("self nil level").size(), 1u);
  EXPECT_EQ(w.logged("self " + std::to_string(handle(a)) + " entity").size(), 1u);
}

TEST(ScriptApi, ScriptsRunLevelScriptsFirstThenEntitiesInIdOrder) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("order.lua", R"(
    function on_update() halogen.log("update", params.tag) end)");
  // Entities created in one order, components attached in another: the run order is by entity.
  const ecs::Entity a = w.entity("a");
  const ecs::Entity b = w.entity("b");
  const ecs::Entity c = w.entity("c");
  w.attach(c, path, {{"tag", "c"}});
  w.attach(a, path, {{"tag", "a"}});
  w.host().add_level_script(path, {{"tag", "level0"}});
  w.attach(b, path, {{"tag", "b"}});
  w.host().add_level_script(path, {{"tag", "level1"}});
  w.tick();
  std::vector<std::string> order;
  for (const std::string& line : w.logged("update")) order.push_back(line.substr(line.rfind(' ') + 1));
  EXPECT_EQ(order, (std::vector<std::string>{"level0", "level1", "a", "b", "c"}));
  const std::vector<ScriptStatus> status = w.host().scripts();
  ASSERT_EQ(status.size(), 5u);
  EXPECT_EQ(status[2].entity, a);
}

TEST(ScriptApi, AScriptGoesAwayWithItsEntityOrItsComponent) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("tick.lua", "function on_update() halogen.log('tick', params.tag) end");
  const ecs::Entity a = w.entity("a");
  const ecs::Entity b = w.entity("b");
  w.attach(a, path, {{"tag", "a"}});
  w.attach(b, path, {{"tag", "b"}});
  w.tick();
  EXPECT_EQ(w.host().scripts().size(), 2u);
  w.registry.destroy(a);
  w.registry.remove<ScriptComponent>(b);
  w.log.clear();
  w.tick();
  EXPECT_TRUE(w.log.empty());
  EXPECT_TRUE(w.host().scripts().empty());
}

}  // namespace
}  // namespace halogen::scripts
