// halogen.attach, detach and get_parent (label `scripts`): linked in place, followed from the same
// tick, unlinked in place; loops and the level's own entities refused with a message.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/scripts/script_component.h"
#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::Parent;
using gameplay::Transform;
using gameplay::WorldTransform;
using testing::expect_no_errors;
using testing::ScriptWorld;
using testing::TempDir;

glm::dvec3 world_position(const ScriptWorld& w, ecs::Entity e) { return glm::dvec3(w.registry.get<WorldTransform>(e).world[3]); }

TEST(ScriptHierarchy, AttachKeepsTheChildInPlaceThenItFollowsAndDetachLeavesItWhereItIs) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity cart = w.entity("cart", Transform{glm::dvec3(10, 0, 0)});
  w.host().add_level_script(dir.write("ride.lua", R"(
    function on_spawn()
      lamp = halogen.spawn({ name = "lamp", position = { 11, 2, 0 } })
      halogen.attach(lamp, halogen.find("cart"))
      halogen.log("parent", halogen.get_parent(lamp) == halogen.find("cart"))
      local ok, err = pcall(halogen.attach, halogen.find("cart"), lamp)
      halogen.log("cart", ok, err)
    end
    function on_update(dt)
      local t = halogen.tick()
      if t == 2 then
        halogen.set_position(halogen.find("cart"), { 20, 0, 0 })
      elseif t == 3 then
        halogen.detach(lamp)
        halogen.log("detached", halogen.get_parent(lamp) == nil)
      elseif t == 4 then
        halogen.set_position(halogen.find("cart"), { 30, 0, 0 })
      end
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("parent true").size(), 1u);
  // The cart is the level's: a script may not hang it under anything.
  ASSERT_EQ(w.logged("cart false halogen.attach: entity(").size(), 1u);
  EXPECT_NE(w.logged("cart")[0].find("scripts attach only what they spawned"), std::string::npos) << w.logged("cart")[0];
  ecs::Entity lamp = ecs::null_entity;
  w.registry.view<const gameplay::NameComponent>().each([&](ecs::Entity e, const gameplay::NameComponent& n) {
    if (n.name == "lamp") lamp = e;
  });
  ASSERT_FALSE(ecs::is_null(lamp));
  EXPECT_EQ(w.registry.get<Parent>(lamp).entity, cart);
  EXPECT_EQ(w.registry.get<Transform>(lamp).position, glm::dvec3(1, 2, 0));  // relative to the cart
  EXPECT_EQ(world_position(w, lamp), glm::dvec3(11, 2, 0));                  // where it was spawned
  w.tick();  // tick 2: the cart moves, the lamp with it
  EXPECT_EQ(world_position(w, lamp), glm::dvec3(21, 2, 0));
  w.tick(2);  // tick 3 detaches in place; tick 4 moves the cart without it
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("detached true").size(), 1u);
  EXPECT_EQ(w.registry.try_get<Parent>(lamp), nullptr);
  EXPECT_EQ(world_position(w, lamp), glm::dvec3(21, 2, 0));
  EXPECT_EQ(world_position(w, cart), glm::dvec3(30, 0, 0));
}

TEST(ScriptHierarchy, ALoopIsRefusedNamingBothEntities) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("loop.lua", R"(
    function on_spawn()
      local a = halogen.spawn({ position = { 0, 0, 0 } })
      local b = halogen.spawn({ position = { 1, 0, 0 } })
      halogen.attach(b, a)
      local ok, err = pcall(halogen.attach, a, b)
      halogen.log("loop", ok, err)
      ok, err = pcall(halogen.attach, a, a)
      halogen.log("self", ok, err)
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  ASSERT_EQ(w.logged("loop false halogen.attach: entity(").size(), 1u);
  EXPECT_NE(w.logged("loop")[0].find("would make a loop"), std::string::npos) << w.logged("loop")[0];
  EXPECT_EQ(w.logged("self false").size(), 1u);
  EXPECT_EQ(w.registry.size<Parent>(), 1u);
}

}  // namespace
}  // namespace halogen::scripts
