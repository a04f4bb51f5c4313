// halogen.probes, get_probe and set_probe (issue 21's probe component from Lua): a script lists
// the level's probes, reads a probe's baked coefficients, moves it and gives it new ones; a
// wrong field changes nothing and names itself, an entity without a probe says so.
#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::ProbeComponent;
using testing::expect_no_errors;
using testing::ScriptWorld;
using testing::TempDir;

ecs::Entity add_probe(ScriptWorld& w, glm::dvec3 at, float red) {
  ProbeComponent p;
  p.position = at;
  p.radius = 3.0f;
  p.sh[0] = {red, 0.25f, 0.125f};
  p.sh[8] = {-0.5f, 0.0f, 1.0f};
  p.baked = true;
  const ecs::Entity e = w.registry.create();
  w.registry.emplace<ProbeComponent>(e, p);
  return e;
}

TEST(ScriptProbes, AScriptListsTheProbesReadsTheirCoefficientsAndMovesOne) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity a = add_probe(w, {1.0, 2.0, 3.0}, 0.5f);
  const ecs::Entity b = add_probe(w, {-4.0, 1.0, 0.0}, 2.0f);
  w.host().add_level_script(dir.write("probes.lua", R"(
    local done = false
    function on_update(dt)
      if done then return end
      done = true
      local list = halogen.probes()
      local p = halogen.get_probe(list[1])
      halogen.log("probes", #list, p.position.x, p.position.y, p.position.z, p.radius, p.baked,
                  p.sh[1].r, p.sh[1].g, p.sh[1].b, p.sh[9].r, p.sh[9].b, #p.sh)
      halogen.log("second", halogen.get_probe(list[2]).sh[1].r)
      halogen.set_probe(list[2], { position = { x = 10, z = -2 }, radius = 6.5 })
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("probes 2 1.0 2.0 3.0 3.0 true 0.5 0.25 0.125 -0.5 1.0 9").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  EXPECT_EQ(w.logged("second 2.0").size(), 1u);
  const ProbeComponent& moved = w.registry.get<ProbeComponent>(b);
  EXPECT_EQ(moved.position, glm::dvec3(10.0, 1.0, -2.0));  // y kept
  EXPECT_EQ(moved.radius, 6.5f);
  EXPECT_EQ(moved.sh[0].r, 2.0f);  // coefficients kept
  EXPECT_EQ(w.registry.get<ProbeComponent>(a).position, glm::dvec3(1.0, 2.0, 3.0));
}

TEST(ScriptProbes, NewCoefficientsMakeAnUnbakedProbeBaked) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity e = w.registry.create();
  w.registry.emplace<ProbeComponent>(e, ProbeComponent{});
  w.host().add_level_script(dir.write("light.lua", R"(
    local done = false
    function on_update(dt)
      if done then return end
      done = true
      local p = halogen.probes()[1]
      halogen.log("before", halogen.get_probe(p).baked)
      local sh = {}
      for i = 1, 9 do sh[i] = { r = i, g = 0, b = -i } end
      halogen.set_probe(p, { sh = sh })
    end)"));
  w.tick(2);
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("before false").size(), 1u);
  const ProbeComponent& p = w.registry.get<ProbeComponent>(e);
  EXPECT_TRUE(p.baked);
  EXPECT_EQ(p.sh[4], glm::vec3(5.0f, 0.0f, -5.0f));
}

TEST(ScriptProbes, AWrongFieldChangesNothingAndNamesItselfAndAnEntityWithoutAProbeSaysSo) {
  const char* cases[][2] = {
      {"halogen.set_probe(p, { position = { x = 5 }, radius = 0 })", "radius is out of range (0; expected metres in (0, 1000])"},
      {"halogen.set_probe(p, { position = { x = 5 }, colour = 1 })", "unknown field 'colour' (position, radius, sh)"},
      {"halogen.set_probe(p, { position = { x = 0/0 } })", "position.x is not a finite number"},
      {"halogen.set_probe(p, { position = { y = 2e9 } })", "position.y is out of range"},
      {"halogen.set_probe(p, { sh = { { r = 1 } } })", "sh must be an array of 9 colours"},
      {"halogen.get_probe(halogen.find('crate'))", "has no probe"},
  };
  for (const auto& c : cases) {
    TempDir dir;
    ScriptWorld w;
    const ecs::Entity probe = add_probe(w, {1.0, 2.0, 3.0}, 0.5f);
    w.entity("crate");
    w.host().add_level_script(dir.write("bad.lua", std::string("function on_update(dt) local p = halogen.probes()[1] ") + c[0] + " end"));
    w.tick(1);
    ASSERT_EQ(w.host().errors().size(), 1u) << c[0];
    EXPECT_NE(w.host().errors()[0].message.find(c[1]), std::string::npos) << w.host().errors()[0].message;
    const ProbeComponent& p = w.registry.get<ProbeComponent>(probe);
    EXPECT_EQ(p.position, glm::dvec3(1.0, 2.0, 3.0)) << c[0];
    EXPECT_EQ(p.radius, 3.0f) << c[0];
  }
}

}  // namespace
}  // namespace halogen::scripts
