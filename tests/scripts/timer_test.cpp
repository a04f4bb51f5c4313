// Timers run on simulation time (the host's step, never the wall clock); the random source is
// deterministic per level seed, script path and entity.
#include <cmath>

#include <gtest/gtest.h>

#include "halogen/testing/second_process.h"
#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;

// Simulation times the script logged with `tag`, in order.
std::vector<double> times(const ScriptWorld& w, const std::string& tag) {
  std::vector<double> out;
  for (const std::string& line : w.logged(tag + " ")) out.push_back(std::stod(line.substr(line.rfind(' ') + 1)));
  return out;
}

// The clock is the tick count times the step (from the last step change), so it does not
// drift: the running sum of 1/60 it replaced is 2e-12 s off 60 s after 3600 ticks, which this
// equality would catch (the day-long figures: tests/stability/time_test.cpp).
TEST(ScriptTimers, TheClockIsTheTickCountTimesTheStepAndDoesNotDrift) {
  ScriptWorld w;
  w.tick(3600);
  EXPECT_EQ(w.host().time(), 3600.0 / 60.0);
  w.host().set_step(0.1);
  w.tick(1000);
  EXPECT_EQ(w.host().time(), 60.0 + 1000 * 0.1) << "after a step change the clock goes on from where it was";
}

TEST(ScriptTimers, AfterFiresOnceWhenItsSimulationTimeComes) {
  TempDir dir;
  ScriptWorld w;
  w.host().set_step(0.125);
  w.host().add_level_script(dir.write("after.lua", R"(
    function on_spawn()
      halogen.log("spawned", halogen.time())
      halogen.after(0.5, function() halogen.log("fired", halogen.time()) end)
      halogen.after(0, function() halogen.log("now", halogen.time()) end)
    end)"));
  w.tick(12);
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(times(w, "spawned"), (std::vector<double>{0.125}));
  EXPECT_EQ(times(w, "fired"), (std::vector<double>{0.625}));
  EXPECT_EQ(times(w, "now"), (std::vector<double>{0.125}));
}

TEST(ScriptTimers, EveryFiresOncePerPeriodAndCatchesUpWithinATick) {
  TempDir dir;
  ScriptWorld w;
  w.host().set_step(0.125);
  w.host().add_level_script(dir.write("every.lua", R"(
    count = 0
    function on_spawn()
      halogen.every(0.25, function() halogen.log("slow", halogen.time()) end)
      halogen.every(0.05, function() count = count + 1 end)
    end
    function on_update() halogen.log("count", count) end)"));
  w.tick(8);  // up to t = 1.0
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(times(w, "slow"), (std::vector<double>{0.375, 0.625, 0.875}));
  // Due at 0.175, 0.225, ...: by t = 1.0, floor((1.0 - 0.125) / 0.05) = 17 calls.
  EXPECT_EQ(times(w, "count").back(), 17.0);
}

TEST(ScriptTimers, CancelStopsATimerAndTimersFollowTheStepNotTheClock) {
  TempDir dir;
  ScriptWorld w;
  w.host().set_step(3600.0);  // one hour per tick: a wall-clock timer would never fire here
  w.host().add_level_script(dir.write("cancel.lua", R"(
    function on_spawn()
      local id = halogen.every(1800, function() halogen.log("cancelled one fired") end)
      halogen.every(7200, function() halogen.log("hours", halogen.time() / 3600) end)
      halogen.log("cancel", halogen.cancel(id), halogen.cancel(id))
    end)"));
  w.tick(5);
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(w.logged("cancel true false").size(), 1u);
  EXPECT_TRUE(w.logged("cancelled one fired").empty());
  EXPECT_EQ(times(w, "hours"), (std::vector<double>{3.0, 5.0}));
}

TEST(ScriptTimers, ATimerCallbackErrorIsReportedAsATimerError) {
  TempDir dir;
  ScriptWorld w;
  w.host().set_step(0.5);
  w.host().add_level_script(dir.write("bad_timer.lua", R"(
    function on_spawn()
      halogen.after(1, function()
        local t = nil
        return t.field
      end)
    end)"));
  w.tick(3);
  ASSERT_EQ(w.host().errors().size(), 1u);
  EXPECT_EQ(w.host().errors()[0].hook, "timer");
  EXPECT_EQ(w.host().errors()[0].line, 5);
  EXPECT_EQ(w.host().errors()[0].tick, 3u);
}

// Intensity and enabled of every flicker light, tick by tick.
std::vector<float> flicker_trace(std::uint64_t seed, int ticks) {
  ScriptConfig config;
  config.level_seed = seed;
  ScriptWorld w(config);
  std::vector<ecs::Entity> lights;
  for (int i = 0; i < 8; ++i) {
    lights.push_back(w.light("tube" + std::to_string(i), render::LocalLightType::point));
    w.attach(lights.back(), testing::example("flicker.lua"), {{"dropout", "0.05"}});
  }
  std::vector<float> trace;
  for (int t = 0; t < ticks; ++t) {
    w.tick();
    for (ecs::Entity e : lights) {
      trace.push_back(w.light_of(e).light.intensity);
      trace.push_back(w.light_of(e).enabled ? 1.0f : 0.0f);
    }
  }
  EXPECT_TRUE(w.host().errors().empty());
  return trace;
}

// The same seed in a second process (another address-space layout, clock and heap: what Lua
// seeds its string hashes from) gives the same light values to the bit.
TEST(ScriptDeterminism, TheSameSeedGivesIdenticalLightValuesInASecondProcess) {
  const std::vector<float> a = flicker_trace(42, 200);
  const std::string bits(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(float));
  EXPECT_EQ(halogen::testing::result_of_a_second_process(bits), bits) << "the trace differs in a second process";
  const std::vector<float> other = flicker_trace(43, 200);
  ASSERT_EQ(a.size(), 200u * 16u);
  EXPECT_NE(a, other);
  // Each light has its own sequence (the seed mixes in the entity).
  std::vector<float> first, second;
  for (std::size_t i = 0; i < a.size(); i += 16) {
    first.push_back(a[i]);
    second.push_back(a[i + 2]);
  }
  EXPECT_NE(first, second);
}

TEST(ScriptDeterminism, MathRandomseedRestartsTheScriptsSequence) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("seed.lua", R"(
    function on_spawn()
      math.randomseed(7)
      local a = { math.random(1, 1000000), math.random(), halogen.random(6) }
      math.randomseed(7)
      local b = { math.random(1, 1000000), math.random(), halogen.random(6) }
      halogen.log("same", a[1] == b[1] and a[2] == b[2] and a[3] == b[3])
      local ok = true
      for i = 1, 1000 do
        local d = math.random(6)
        local f = math.random()
        ok = ok and d >= 1 and d <= 6 and math.type(d) == "integer" and f >= 0 and f < 1
      end
      halogen.log("ranges", ok)
    end)"));
  w.tick();
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(w.logged("same true").size(), 1u);
  EXPECT_EQ(w.logged("ranges true").size(), 1u);
}

// pairs() walks keys in a canonical order (booleans, numbers ascending, strings bytewise), not
// Lua's hash order, which is seeded per state from the clock and addresses: a script that
// spawns one entity per key spawns them in the same order in every run (replays depend on it).
TEST(ScriptDeterminism, PairsWalksKeysInACanonicalOrder) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("pairs.lua", R"(
    function on_spawn()
      local t = {}
      for _, k in ipairs({ "theta", "alpha", "eta", "beta", "zeta", "gamma", "eps", "delta" }) do t[k] = #k end
      t[10], t[2], t[-1.5], t[true], t[false] = "a", "b", "c", "d", "e"
      local order = {}
      for k, v in pairs(t) do order[#order + 1] = tostring(k) .. "=" .. tostring(v) end
      halogen.log("order", table.concat(order, " "))
      local seen = 0
      for k in pairs(t) do  -- clearing keys during the walk: the cleared ones are skipped
        seen = seen + 1
        t.zeta, t.theta = nil, nil
      end
      halogen.log("seen", seen)
      local proxy = setmetatable({}, { __pairs = function() return function(_, k) if not k then return 1, "m" end end, nil, nil end })
      for k, v in pairs(proxy) do halogen.log("meta", k, v) end
    end)"));
  w.tick();
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(w.logged("order false=e true=d -1.5=c 2=b 10=a alpha=5 beta=4 delta=5 eps=3 eta=3 gamma=5 theta=5 zeta=4").size(), 1u);
  EXPECT_EQ(w.logged("seen 11").size(), 1u);
  EXPECT_EQ(w.logged("meta 1 m").size(), 1u);
}

}  // namespace
}  // namespace halogen::scripts
