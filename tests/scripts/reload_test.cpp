// Hot reload: a script whose file changes is reloaded in place (same entity, fresh state,
// on_spawn again); a broken version disables it with an error, a fixed one brings it back.
#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;

std::string version(int intensity) {
  return "function on_spawn() halogen.log('spawn', " + std::to_string(intensity) +
         ", self) end\n"
         "function on_update() halogen.set_light(self, { intensity = " +
         std::to_string(intensity) + " }) end\n";
}

ScriptConfig every(std::uint32_t ticks) {
  ScriptConfig c;
  c.reload_check_interval = ticks;
  return c;
}

TEST(ScriptReload, AChangedFileRunsItsNewVersionOnTheSameEntity) {
  TempDir dir;
  ScriptWorld w(every(1));
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  const std::string path = dir.write("lamp.lua", version(2));
  w.attach(lamp, path);
  w.tick(2);
  EXPECT_EQ(w.light_of(lamp).light.intensity, 2.0f);
  dir.write("lamp.lua", version(5));
  w.tick();
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(w.light_of(lamp).light.intensity, 5.0f);
  // on_spawn ran again, with the same self.
  const std::string self = std::to_string(testing::handle(lamp));
  EXPECT_EQ(w.logged("spawn 2 " + self).size(), 1u);
  EXPECT_EQ(w.logged("spawn 5 " + self).size(), 1u);
  ASSERT_EQ(w.host().scripts().size(), 1u);
  EXPECT_EQ(w.host().scripts()[0].loads, 2u);
  EXPECT_EQ(w.host().scripts()[0].entity, lamp);
}

TEST(ScriptReload, AReloadStartsFromAFreshStateWithoutTheOldTimers) {
  TempDir dir;
  ScriptWorld w(every(1));
  const std::string path = dir.write("timers.lua", R"(
    counter = (counter or 0) + 1
    function on_spawn() halogen.every(0.001, function() halogen.log("old timer") end) end)");
  w.host().add_level_script(path);
  w.tick(2);
  EXPECT_FALSE(w.logged("old timer").empty());
  dir.write("timers.lua", "function on_update() halogen.log('counter', tostring(counter)) end");
  w.log.clear();
  w.tick();
  EXPECT_TRUE(w.logged("old timer").empty());
  EXPECT_EQ(w.logged("counter nil").size(), 1u);
}

TEST(ScriptReload, ABrokenReloadDisablesTheScriptAndAFixedOneReenablesIt) {
  TempDir dir;
  ScriptWorld w(every(1));
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  const std::string path = dir.write("lamp.lua", version(2));
  w.attach(lamp, path);
  w.tick(2);
  ASSERT_TRUE(w.host().enabled(lamp));

  dir.write("lamp.lua", "function on_update()\n  halogen.set_light(self, { intensity = 9 \nend\n");
  w.tick(3);
  ASSERT_EQ(w.host().errors().size(), 1u);
  const ScriptError& e = w.host().errors()[0];
  EXPECT_EQ(e.kind, ErrorKind::syntax);
  EXPECT_EQ(e.hook, "load");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.script, path);
  EXPECT_FALSE(w.host().enabled(lamp));
  EXPECT_EQ(w.light_of(lamp).light.intensity, 2.0f);  // the old version no longer runs either

  dir.write("lamp.lua", version(7));
  w.tick();
  EXPECT_EQ(w.host().errors().size(), 1u);
  EXPECT_TRUE(w.host().enabled(lamp));
  EXPECT_EQ(w.light_of(lamp).light.intensity, 7.0f);
}

TEST(ScriptReload, AScriptDisabledByARuntimeErrorIsRetriedWhenItsFileChanges) {
  TempDir dir;
  ScriptWorld w(every(1));
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("lamp.lua", "function on_update() error('boom') end"));
  w.tick();
  EXPECT_FALSE(w.host().enabled(lamp));
  dir.write("lamp.lua", version(3));
  w.tick();
  EXPECT_TRUE(w.host().enabled(lamp));
  EXPECT_EQ(w.light_of(lamp).light.intensity, 3.0f);
}

TEST(ScriptReload, FilesAreCheckedEveryIntervalTicksAndNeverWithZero) {
  TempDir dir;
  ScriptWorld w(every(5));
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("lamp.lua", version(1)));
  w.tick();  // tick 1
  dir.write("lamp.lua", version(4));
  w.tick(3);  // ticks 2..4: not checked yet
  EXPECT_EQ(w.light_of(lamp).light.intensity, 1.0f);
  w.tick();  // tick 5
  EXPECT_EQ(w.light_of(lamp).light.intensity, 4.0f);

  ScriptWorld never(every(0));
  const ecs::Entity other = never.light("lamp", render::LocalLightType::point);
  never.attach(other, dir.write("other.lua", version(1)));
  never.tick();
  dir.write("other.lua", version(4));
  never.tick(20);
  EXPECT_EQ(never.light_of(other).light.intensity, 1.0f);
}

TEST(ScriptReload, ChangingTheComponentsPathLoadsTheOtherScript) {
  TempDir dir;
  ScriptWorld w(every(0));
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::point);
  w.attach(lamp, dir.write("a.lua", version(1)));
  const std::string b = dir.write("b.lua", version(6));
  w.tick();
  w.registry.write<ScriptComponent>(lamp).path = b;
  w.tick();
  EXPECT_EQ(w.light_of(lamp).light.intensity, 6.0f);
  EXPECT_EQ(w.host().scripts()[0].path, b);
}

}  // namespace
}  // namespace halogen::scripts
