// The sandbox's limits at their edge (issue 26): a hook call just within the instruction
// budget, the memory cap, the spawn reserve and the wall-clock deadline runs, and one just past
// fails. The scripts are calibrated by measurement, not by assumption: the instruction cost of
// a loop is counted instruction by instruction (ScriptConfig::count_every_instruction), the
// bytes a string takes by Lua's own count (collectgarbage "count", which is what the capped
// allocator counts: ScriptStatus::memory_used), the speed of a loop by the clock. The default
// limits are the documented ones (docs/scripts.md), so a default that drifts fails here too.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

// docs/scripts.md, "ScriptConfig (defaults)".
constexpr std::uint64_t kDocumentedBudget = 1'000'000;
constexpr std::size_t kDocumentedMemoryLimit = std::size_t{8} << 20;
constexpr std::uint32_t kDocumentedSpawnReserve = 128;
constexpr std::chrono::milliseconds kDocumentedDeadline{100};

// on_update runs an empty numeric for loop of n turns: one FORLOOP instruction per turn.
std::string loop_script(std::uint64_t n) {
  return "function on_update()\n  for i = 1, " + std::to_string(n) + " do end\nend\n";
}

// The instructions one on_update of loop_script(n) runs, counted one by one.
std::uint64_t counted_loop_cost(TempDir& dir, std::uint64_t n) {
  ScriptConfig config;
  config.count_every_instruction = true;
  config.instruction_budget = UINT64_MAX;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("count" + std::to_string(n) + ".lua", loop_script(n)));
  w.tick();
  testing::expect_no_errors(w.host());
  return w.host().scripts().at(0).instructions;
}

// The fixed part of loop_script's cost (the call's own instructions), checked to be linear in n.
std::uint64_t loop_overhead(TempDir& dir) {
  const std::uint64_t a = counted_loop_cost(dir, 1000), b = counted_loop_cost(dir, 3000);
  EXPECT_EQ(b - a, 2000u) << "a loop turn is one instruction";
  EXPECT_GT(a, 1000u);
  EXPECT_LT(a, 1020u);
  return a - 1000;
}

// Runs loop_script(n) for one tick under `config`; the error, if any.
const ScriptError* run_loop(TempDir& dir, const ScriptConfig& config, std::uint64_t n, std::uint64_t* counted = nullptr) {
  static ScriptError copy;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("loop" + std::to_string(n) + ".lua", loop_script(n)));
  w.tick();
  if (counted) *counted = w.host().scripts().at(0).instructions;
  if (w.host().errors().empty()) return nullptr;
  copy = w.host().errors()[0];
  return &copy;
}

TEST(ScriptLimits, TheDefaultBudgetAllowsItsMillionInstructionsAndNotOneMore) {
  TempDir dir;
  const std::uint64_t overhead = loop_overhead(dir);
  const ScriptConfig defaults;
  std::uint64_t counted = 0;
  // Exactly the documented budget: runs, and the budget's own count (in steps of 1,000) says so.
  const ScriptError* under = run_loop(dir, defaults, kDocumentedBudget - overhead, &counted);
  EXPECT_EQ(under, nullptr) << under->message;
  EXPECT_EQ(counted, kDocumentedBudget);
  // One instruction more: stopped.
  const ScriptError* over = run_loop(dir, defaults, kDocumentedBudget - overhead + 1);
  ASSERT_NE(over, nullptr) << "a call of budget + 1 instructions ran to its end";
  EXPECT_EQ(over->kind, ErrorKind::budget);
  EXPECT_NE(over->message.find("instruction budget of 1000000 exceeded"), std::string::npos) << over->message;
  // Well under and well over, for scale: a thousandth of the budget, and a thousand times it.
  EXPECT_EQ(run_loop(dir, defaults, kDocumentedBudget / 1000), nullptr);
  const ScriptError* far = run_loop(dir, defaults, kDocumentedBudget * 1000);
  ASSERT_NE(far, nullptr);
  EXPECT_EQ(far->kind, ErrorKind::budget);
}

TEST(ScriptLimits, AConfiguredBudgetThatIsNoMultipleOfTheStepHoldsToTheInstruction) {
  TempDir dir;
  const std::uint64_t overhead = loop_overhead(dir);
  for (bool every : {false, true}) {
    SCOPED_TRACE(every ? "counting every instruction" : "counting in steps of 1,000");
    ScriptConfig config;
    config.instruction_budget = 12'345;
    config.count_every_instruction = every;
    std::uint64_t counted = 0;
    const ScriptError* under = run_loop(dir, config, 12'345 - overhead, &counted);
    EXPECT_EQ(under, nullptr) << under->message;
    if (every) {
      EXPECT_EQ(counted, 12'345u);
    } else {  // the count stands at the last step the hook saw
      EXPECT_LE(counted, 12'345u);
      EXPECT_GT(counted, 12'345u - 1000u);
    }
    const ScriptError* over = run_loop(dir, config, 12'345 - overhead + 1);
    ASSERT_NE(over, nullptr);
    EXPECT_EQ(over->kind, ErrorKind::budget);
    EXPECT_NE(over->message.find("instruction budget of 12345 exceeded"), std::string::npos) << over->message;
  }
}

// A script that cuts a string from a half-cap one so that its allocation ends exactly `over`
// bytes past the cap (over <= 0: at or under it). The collector is stopped before the count, so
// nothing is freed or moved between the count and the allocation; the string's header (what a
// string takes beyond its characters) is measured in on_spawn the same way.
std::string cut_at_cap_script(std::size_t cap, long over) {
  return R"(-- line 1
local cap, over = )" + std::to_string(cap) + ", " + std::to_string(over) + R"(
local big, header
function on_spawn()
  local quarter = string.rep("x", cap // 4)
  big = quarter .. quarter
  quarter = nil
  collectgarbage("collect")
  collectgarbage("stop")
  local before = collectgarbage("count") * 1024
  local probe = string.sub(big, 1, 1000)
  header = collectgarbage("count") * 1024 - before - 1000
  halogen.log("header", header)
  collectgarbage("restart")
end
function on_update()
  collectgarbage("collect")
  collectgarbage("stop")
  local warm = string.sub(big, 1, 0)
  local used = collectgarbage("count") * 1024
  local cut = string.sub(big, 1, cap - used - header + over)
end
)";
}

// The default cap with the wall-clock deadline out of the way: copying and collecting 8 MiB takes
// tens of milliseconds under ASan, and on a loaded machine the default 100 ms deadline then fired
// first (seen once in the ASan suite while fuzzers and builds shared the cores).
ScriptConfig default_cap_without_deadline() {
  ScriptConfig config;
  config.call_deadline = std::chrono::milliseconds(0);
  return config;
}

TEST(ScriptLimits, AnAllocationThatFillsTheDefaultMemoryCapExactlySucceedsAndOneByteMoreFails) {
  TempDir dir;
  {
    ScriptWorld w(default_cap_without_deadline());  // the default cap
    w.host().add_level_script(dir.write("at_cap.lua", cut_at_cap_script(kDocumentedMemoryLimit, 0)));
    w.tick();
    testing::expect_no_errors(w.host());
    ASSERT_EQ(w.logged("header").size(), 1u);
    const ScriptStatus s = w.host().scripts().at(0);
    EXPECT_TRUE(s.enabled);
    // The state now holds exactly the cap: Lua's count and the allocator's agree to the byte.
    EXPECT_EQ(s.memory_used, kDocumentedMemoryLimit);
  }
  {
    ScriptWorld w(default_cap_without_deadline());
    const std::string path = dir.write("past_cap.lua", cut_at_cap_script(kDocumentedMemoryLimit, 1));
    w.host().add_level_script(path);
    w.tick();
    ASSERT_EQ(w.host().errors().size(), 1u);
    const ScriptError& e = w.host().errors()[0];
    EXPECT_EQ(e.kind, ErrorKind::memory) << e.message;
    EXPECT_EQ(e.hook, "on_update");
    EXPECT_EQ(e.line, 21) << e.message;
    EXPECT_NE(e.message.find("memory cap of 8388608 bytes reached"), std::string::npos) << e.message;
    EXPECT_FALSE(w.host().level_script_enabled(0));
  }
}

TEST(ScriptLimits, AConfiguredMemoryCapHoldsToTheByte) {
  TempDir dir;
  ScriptConfig config = default_cap_without_deadline();
  config.memory_limit = 3'000'001;  // odd, and no power of two
  for (long over : {-1L, 0L, 1L, 2L}) {
    SCOPED_TRACE("bytes past the cap: " + std::to_string(over));
    ScriptWorld w(config);
    w.host().add_level_script(dir.write("cap" + std::to_string(over + 1) + ".lua", cut_at_cap_script(config.memory_limit, over)));
    w.tick();
    if (over <= 0) {
      testing::expect_no_errors(w.host());
      EXPECT_EQ(w.host().scripts().at(0).memory_used, std::size_t(3'000'001 + over));
    } else {
      ASSERT_EQ(w.host().errors().size(), 1u);
      EXPECT_EQ(w.host().errors()[0].kind, ErrorKind::memory) << w.host().errors()[0].message;
    }
  }
}

// `count` spawns per on_update, in one script or split over two (run one after the other).
std::string spawn_script(std::uint32_t count) {
  return "function on_update()\n  for i = 1, " + std::to_string(count) + " do halogen.spawn() end\nend\n";
}

TEST(ScriptLimits, TheDefaultSpawnReserveTakesItsHundredAndTwentyEightSpawnsATickAndNotOneMore) {
  TempDir dir;
  {
    ScriptWorld w;
    w.host().add_level_script(dir.write("full.lua", spawn_script(kDocumentedSpawnReserve)));
    w.tick(2);  // the reserve is topped up between ticks
    testing::expect_no_errors(w.host());
    EXPECT_EQ(w.registry.size<gameplay::Transform>(), 2u * kDocumentedSpawnReserve);
  }
  {
    ScriptWorld w;
    w.host().add_level_script(dir.write("one_more.lua", spawn_script(kDocumentedSpawnReserve + 1)));
    w.tick();
    ASSERT_EQ(w.host().errors().size(), 1u);
    EXPECT_NE(w.host().errors()[0].message.find("more than 128 spawns in one tick"), std::string::npos)
        << w.host().errors()[0].message;
  }
  // All scripts together: 100 + 28 fit, 100 + 29 do not (the second script fails).
  for (std::uint32_t second : {28u, 29u}) {
    ScriptWorld w;
    w.host().add_level_script(dir.write("first.lua", spawn_script(100)));
    w.host().add_level_script(dir.write("second" + std::to_string(second) + ".lua", spawn_script(second)));
    w.tick();
    if (second == 28) {
      testing::expect_no_errors(w.host());
      EXPECT_EQ(w.registry.size<gameplay::Transform>(), 128u);
    } else {
      ASSERT_EQ(w.host().errors().size(), 1u);
      EXPECT_EQ(w.host().errors()[0].script, dir.write("second29.lua", spawn_script(29)));
      EXPECT_TRUE(w.host().level_script_enabled(0));
    }
  }
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Turns of the empty loop per second on this machine now: the fastest of three timed on_updates
// of 3 million turns (the fastest is the least disturbed by other processes).
double loop_turns_per_second(TempDir& dir) {
  ScriptConfig config;
  config.instruction_budget = UINT64_MAX;
  config.call_deadline = std::chrono::milliseconds(0);
  ScriptWorld w(config);
  constexpr std::uint64_t kTurns = 3'000'000;
  w.host().add_level_script(dir.write("speed.lua", loop_script(kTurns)));
  w.tick();  // loads it (and runs one on_update)
  double fastest = 1e9;
  for (int i = 0; i < 3; ++i) {
    const Clock::time_point start = Clock::now();
    w.tick();
    fastest = std::min(fastest, seconds_since(start));
  }
  testing::expect_no_errors(w.host());
  return double(kTurns) / fastest;
}

// The wall clock is shared with other processes, so the edge is a factor, not a byte: a call
// of a tenth of the deadline runs every time, one of ten deadlines is stopped at the deadline.
TEST(ScriptLimits, TheDefaultDeadlineLetsATenthOfItRunAndStopsTenTimesItAtTheDeadline) {
  TempDir dir;
  const double rate = loop_turns_per_second(dir);
  const double deadline = std::chrono::duration<double>(kDocumentedDeadline).count();
  ScriptConfig config;  // the default deadline; the budget out of the way
  config.instruction_budget = UINT64_MAX;
  {
    ScriptWorld w(config);
    w.host().add_level_script(dir.write("tenth.lua", loop_script(std::uint64_t(rate * deadline / 10))));
    w.tick(4);
    testing::expect_no_errors(w.host());
  }
  {
    ScriptWorld w(config);
    w.host().add_level_script(dir.write("tenfold.lua", loop_script(std::uint64_t(rate * deadline * 10))));
    const Clock::time_point start = Clock::now();
    w.tick();
    const double took = seconds_since(start);
    ASSERT_EQ(w.host().errors().size(), 1u) << "ten deadlines' worth of loop ran to its end in " << took << " s";
    const ScriptError& e = w.host().errors()[0];
    EXPECT_EQ(e.kind, ErrorKind::deadline);
    EXPECT_NE(e.message.find("deadline of 100 ms exceeded"), std::string::npos) << e.message;
    EXPECT_GE(took, deadline);
    EXPECT_LT(took, 5 * deadline) << "stopped long after the deadline";
  }
}

}  // namespace
}  // namespace halogen::scripts
