// Hostile scripts (issue 25): what a script cannot do to the engine however it is written. A
// finalizer cannot loop (refused at setmetatable), the wall-clock deadline stops loops of costly
// C calls that the instruction budget never sees, costly string functions are refused before
// they run, scripts destroy only what scripts spawned or the level marked, and light and scale
// values outside the scene loader's ranges are refused naming the field. Label `hostile`.
#include <chrono>

#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

constexpr const char* kHeartbeat = "function on_update() halogen.log('beat', halogen.tick()) end";

const ScriptError& only_error(ScriptHost& host) {
  static const ScriptError none;
  EXPECT_EQ(host.errors().size(), 1u);
  return host.errors().empty() ? none : host.errors()[0];
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(HostileScripts, TheDefaultDeadlineIsATenthOfASecondPerCall) {
  EXPECT_EQ(ScriptConfig{}.call_deadline, std::chrono::milliseconds(100));
}

TEST(HostileScripts, ALoopingGcMetamethodIsRefusedAtSetmetatable) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("gc.lua", R"lua(-- line 1
function on_update()
  local t = setmetatable({}, { __gc = function() while true do end end })
end)lua");
  w.host().add_level_script(path);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  const Clock::time_point start = Clock::now();
  w.tick(3);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::runtime);
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.message.find("setmetatable: __gc metamethods are not allowed"), std::string::npos) << e.message;
  EXPECT_EQ(w.logged("beat").size(), 3u);
  EXPECT_LT(seconds_since(start), 5.0);
}

TEST(HostileScripts, AGcFieldAddedToAMetatableLaterNeverRunsNotEvenWhenTheStateCloses) {
  TempDir dir;
  ScriptWorld w;
  // Lua marks objects for finalization at setmetatable only: this __gc is never called, neither
  // by collectgarbage() nor when the failing script's state is closed.
  w.host().add_level_script(dir.write("late_gc.lua", R"lua(
kept = {}
function on_update()
  local mt = {}
  for i = 1, 100 do kept[i] = setmetatable({}, mt) end
  mt.__gc = function() while true do end end
  kept = nil
  collectgarbage()
  halogen.log("collected")
  error("close me")
end)lua"));
  const Clock::time_point start = Clock::now();
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_NE(e.message.find("close me"), std::string::npos) << e.message;
  EXPECT_EQ(w.logged("collected").size(), 1u);
  EXPECT_LT(seconds_since(start), 5.0);
}

TEST(HostileScripts, StringRepInALoopWithinTheMemoryCapIsStoppedByTheDeadline) {
  TempDir dir;
  ScriptConfig config;
  config.call_deadline = std::chrono::milliseconds(50);
  ScriptWorld w(config);
  // A few hundred instructions in all: the instruction budget alone would let it run for
  // seconds (each call copies 1 MB).
  const std::string path = dir.write("rep.lua", R"lua(
function on_update()
  for i = 1, 100000 do local s = string.rep("x", 1024 * 1024) end
end)lua");
  w.host().add_level_script(path);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  const Clock::time_point start = Clock::now();
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::deadline);
  EXPECT_EQ(e.hook, "on_update");
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.message.find("deadline of 50 ms exceeded"), std::string::npos) << e.message;
  EXPECT_EQ(w.logged("beat").size(), 2u);
  EXPECT_LT(seconds_since(start), 2.0);
}

TEST(HostileScripts, TheOrderedPairsHelperInALoopIsStoppedByTheDeadline) {
  TempDir dir;
  ScriptConfig config;
  config.call_deadline = std::chrono::milliseconds(50);
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("pairs.lua", R"lua(
big = {}
for i = 1, 20000 do big["k" .. i] = i end
function on_update()
  for i = 1, 100000 do for k, v in pairs(big) do break end end
end)lua"));
  const Clock::time_point start = Clock::now();
  w.tick();
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::deadline) << e.message;
  EXPECT_LT(seconds_since(start), 3.0);
}

TEST(HostileScripts, PcallCannotCatchTheDeadlineForGood) {
  TempDir dir;
  ScriptConfig config;
  config.call_deadline = std::chrono::milliseconds(30);
  config.instruction_budget = std::uint64_t{1} << 50;  // only the deadline can stop it
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("spin.lua", R"lua(
function on_update()
  while true do pcall(function() while true do end end) end
end)lua"));
  const Clock::time_point start = Clock::now();
  w.tick();
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::deadline) << e.message;
  EXPECT_NE(e.message.find("spin.lua:3: deadline of 30 ms exceeded"), std::string::npos) << e.message;
  EXPECT_LT(seconds_since(start), 2.0);
}

TEST(HostileScripts, ACatastrophicPatternIsRefusedBeforeItRuns) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("pattern.lua", R"lua(
subject = string.rep("a", 20000)
function on_update()
  local ok, err = pcall(string.find, subject, ".-.-.-.-.-b")
  halogen.log("find", ok, err)
  ok, err = pcall(function() return subject:match("a*a*a*a*a*b") end)
  halogen.log("match", ok, err)
  ok, err = pcall(string.gsub, subject, "a-a-a-a-b", "")
  halogen.log("gsub", ok, err)
end)lua"));
  const Clock::time_point start = Clock::now();
  w.tick();
  testing::expect_no_errors(w.host());
  ASSERT_EQ(w.logged("find false").size(), 1u);
  EXPECT_NE(w.logged("find false")[0].find("string.find: pattern too costly for a subject of 20000 bytes"),
            std::string::npos)
      << w.logged("find false")[0];
  EXPECT_EQ(w.logged("match false").size(), 1u);
  EXPECT_EQ(w.logged("gsub false").size(), 1u);
  EXPECT_LT(seconds_since(start), 2.0);
}

TEST(HostileScripts, OrdinaryPatternsStillWorkThroughTheBound) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("patterns.lua", R"lua(
function on_spawn()
  local k, v = ("speed=12"):match("(%w+)=(%w+)")
  local s = ("a,b,,c"):gsub(",", ";")
  local words = {}
  for w in ("one two three"):gmatch("%a+") do words[#words + 1] = w end
  local i, j = string.find("x.y", ".", 1, true)
  local b = ("f(a(b)c)d"):match("%b()")
  local f = ("THE (quick) fox"):find("%f[%a]%a+%f[%A]", 5)
  halogen.log("results", k, v, s, table.concat(words, "+"), i, j, b, f)
end)lua"));
  w.tick();
  testing::expect_no_errors(w.host());
  EXPECT_EQ(w.logged("results speed 12 a;b;;c one+two+three 2 2 (a(b)c) 6").size(), 1u)
      << (w.log.empty() ? "" : w.log.back());
}

TEST(HostileScripts, HugeRepetitionsAndMovesAreRefusedBeforeAnyWork) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("sizes.lua", R"lua(
function on_spawn()
  halogen.log("rep", pcall(string.rep, "", 1 << 50))
  halogen.log("rep2", pcall(string.rep, "ab", 1 << 40, ","))
  halogen.log("move", pcall(table.move, {}, 1, 1 << 60, 2))
  halogen.log("small", string.rep("ab", 3, "-"), #table.move({1, 2, 3}, 1, 3, 1, {}))
end)lua"));
  const Clock::time_point start = Clock::now();
  w.tick();
  testing::expect_no_errors(w.host());
  EXPECT_EQ(w.logged("rep false").size(), 1u);
  EXPECT_EQ(w.logged("over the script's memory cap").size(), 2u);
  EXPECT_EQ(w.logged("move false").size(), 1u);
  EXPECT_EQ(w.logged("small ab-ab-ab 3").size(), 1u);
  EXPECT_LT(seconds_since(start), 2.0);
}

// --- destroy --------------------------------------------------------------------------------

TEST(HostileScripts, DestroyRefusesWhatTheEngineOwnsNamingTheEntity) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity player = w.entity("player");
  w.host().add_level_script(dir.write("kill.lua", R"lua(
function on_update() halogen.destroy(halogen.find("player")) end)lua"));
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_NE(e.message.find("halogen.destroy: " + ecs::to_string(player) + " belongs to the engine or the level"),
            std::string::npos)
      << e.message;
  EXPECT_TRUE(w.registry.valid(player));
}

TEST(HostileScripts, DestroyRemovesWhatAScriptSpawnedInAnEarlierTickAndWhatTheLevelMarked) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity crate = w.entity("crate");
  w.registry.emplace<ScriptDestroyable>(crate);
  w.host().add_level_script(dir.write("spawner.lua", R"lua(
function on_update()
  if halogen.tick() == 1 then halogen.spawn({ name = "spark" }) end
  if halogen.tick() == 2 then
    halogen.destroy(halogen.find("spark"))
    halogen.destroy(halogen.find("crate"))
  end
end)lua"));
  w.tick();
  ASSERT_TRUE(w.registry.valid(crate));
  w.tick(2);
  testing::expect_no_errors(w.host());
  EXPECT_FALSE(w.registry.valid(crate));
  int sparks = 0;
  w.registry.view<const gameplay::NameComponent>().each([&](const gameplay::NameComponent& n) { sparks += n.name == "spark"; });
  EXPECT_EQ(sparks, 0);
}

// --- values ---------------------------------------------------------------------------------

TEST(HostileScripts, LightValuesOutsideTheSceneLoadersRangesAreRefusedNamingTheField) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity lamp = w.light("lamp", render::LocalLightType::spot);
  const gameplay::LightComponent before = w.light_of(lamp);
  w.host().add_level_script(dir.write("values.lua", R"lua(
function on_spawn()
  local lamp = halogen.find("lamp")
  for _, fields in ipairs({ { radius = 1e38 }, { intensity = -1e30 }, { outer_angle = 179.9 },
                            { radius = 0 }, { inner_angle = 80, outer_angle = 40 } }) do
    local ok, err = pcall(halogen.set_light, lamp, fields)
    halogen.log("light", ok, err)
  end
  for _, s in ipairs({ 0 / 0, 0, -1, 1e9, { x = 1, y = 0 / 0, z = 1 } }) do
    local ok, err = pcall(halogen.set_scale, lamp, s)
    halogen.log("scale", ok, err)
  end
  halogen.set_light(lamp, { radius = 5, intensity = 3, outer_angle = 60, inner_angle = 30 })
  halogen.set_scale(lamp, 2)
end)lua"));
  w.tick();
  testing::expect_no_errors(w.host());
  std::string all;
  for (const std::string& line : w.log) all += line + "\n";
  SCOPED_TRACE(all);
  EXPECT_EQ(w.logged("light false").size(), 5u);
  EXPECT_EQ(w.logged("halogen.set_light: radius is out of range (1e+38; expected 0.0001 to 1e+06)").size(), 1u);
  EXPECT_EQ(w.logged("halogen.set_light: radius is out of range").size(), 2u);
  EXPECT_EQ(w.logged("halogen.set_light: intensity is out of range").size(), 1u);
  EXPECT_EQ(w.logged("halogen.set_light: outer_angle is out of range").size(), 1u);
  EXPECT_EQ(w.logged("inner_angle (80.0) is wider than outer_angle (40.0)").size(), 1u);
  EXPECT_EQ(w.logged("scale false").size(), 5u);
  EXPECT_EQ(w.logged("halogen.set_scale: scale is out of range").size(), 4u);
  EXPECT_EQ(w.logged("halogen.set_scale: scale.y is").size(), 1u);
  const gameplay::LightComponent& after = w.light_of(lamp);
  EXPECT_EQ(after.light.radius, 5.0f);
  EXPECT_EQ(after.light.intensity, 3.0f);
  EXPECT_NE(before.light.radius, after.light.radius);
  EXPECT_EQ(w.registry.get<gameplay::Transform>(lamp).scale, glm::vec3(2.0f));
}

}  // namespace
}  // namespace halogen::scripts
