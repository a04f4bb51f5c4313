// Coroutines and the instruction budget (issue 25): Lua counts instructions per thread, so a
// coroutine that ran fewer than one count step before it yielded, ended or was closed used to be
// charged nothing, and a loop of short coroutines ran far past the budget (only the deadline
// stopped it). Here every way a coroutine runs code (coroutine.resume, the function
// coroutine.wrap returns, coroutine.close running a __close handler, the error path of a
// wrapped coroutine, a coroutine resuming others) is driven with work well past the budget and
// no deadline: the budget must stop it, and what ran must stay within the documented bounds
// (docs/scripts.md, "Instruction budget"). Label `hostile`.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;

constexpr std::uint64_t kBudget = 100'000;
constexpr int kTurns = 900;  // one coroutine's loop: under one count step of 1,000

ScriptConfig budget_only() {
  ScriptConfig config;
  config.instruction_budget = kBudget;
  config.call_deadline = std::chrono::milliseconds(0);  // no deadline: only the budget can stop it
  return config;
}

// `body` is a Lua function expression whose call runs one coroutine's worth of work (kTurns loop
// turns, then logs "ran"); on_update starts 2,000 of them (about 18 times the budget).
std::string short_coroutines_script(const std::string& start_one) {
  return "local turns = " + std::to_string(kTurns) + R"(
local function work() for i = 1, turns do end halogen.log("ran") end
function on_update()
  for k = 1, 2000 do
    )" + start_one + R"(
  end
  halogen.log("finished")
end
)";
}

struct Form {
  const char* name;
  const char* start_one;  // Lua statements run 2,000 times
};

const Form kForms[] = {
    {"resume", "coroutine.resume(coroutine.create(work))"},
    {"wrap", "coroutine.wrap(work)()"},
    {"yield then resume again",
     "local co = coroutine.create(function() coroutine.yield() work() end) coroutine.resume(co) coroutine.resume(co)"},
    {"close running a __close handler",
     "local co = coroutine.create(function() local guard <close> = setmetatable({}, {__close = work}) "
     "coroutine.yield() end) coroutine.resume(co) coroutine.close(co)"},
    {"a wrapped coroutine's error closing its variables",
     "pcall(coroutine.wrap(function() local guard <close> = setmetatable({}, {__close = work}) error('x') end))"},
    {"nested in a coroutine", "coroutine.wrap(function() coroutine.resume(coroutine.create(work)) end)()"},
};

TEST(HostileScripts, ShortCoroutinesCannotRunPastTheInstructionBudget) {
  TempDir dir;
  int index = 0;
  for (const Form& form : kForms) {
    SCOPED_TRACE(form.name);
    ScriptWorld w(budget_only());
    const std::string name = "short" + std::to_string(index++) + ".lua";
    w.host().add_level_script(dir.write(name, short_coroutines_script(form.start_one)));
    w.tick();
    EXPECT_EQ(w.host().errors().size(), 1u) << "2,000 coroutines of " << kTurns << " loop turns each ran to the end "
                                            << "under a budget of " << kBudget << " instructions";
    if (w.host().errors().empty()) continue;  // and the other forms are still tried
    const ScriptError& e = w.host().errors()[0];
    EXPECT_EQ(e.kind, ErrorKind::budget) << e.message;
    EXPECT_NE(e.message.find("instruction budget of 100000 exceeded"), std::string::npos) << e.message;
    EXPECT_TRUE(w.logged("finished").empty());
    // The guarantee: all threads of a call together run at most budget + 1,000 instructions.
    const std::uint64_t ran = w.logged("ran").size();
    std::printf("%s: %llu of 2000 coroutines ran before the budget stopped the call\n", form.name,
                static_cast<unsigned long long>(ran));
    EXPECT_LE(ran * kTurns, kBudget + 1000) << ran << " coroutines ran";
    // And the charge is close to what ran (a resume or close of r instructions pays at most
    // 2r + 16): each coroutine runs its 900 turns plus a few dozen instructions of calls.
    EXPECT_GE(ran, kBudget / (2 * (kTurns + 100) + 2 * 16)) << ran << " coroutines ran";
  }
}

// on_update: 300 short coroutines, one coroutine resumed 300 times (a generator), and a wrapped
// one closed with a __close handler; each piece of work a few dozen instructions.
constexpr const char* kMixedCoroutines = R"(
local function work(n) local s = 0 for i = 1, n do s = s + i end return s end
function on_update()
  for k = 1, 300 do coroutine.resume(coroutine.create(work), 20 + k % 7) end
  local gen = coroutine.wrap(function() for k = 1, 300 do coroutine.yield(work(10)) end end)
  for k = 1, 300 do gen() end
  local co = coroutine.create(function()
    local g <close> = setmetatable({}, {__close = function() work(50) end})
    coroutine.yield()
  end)
  coroutine.resume(co)
  coroutine.close(co)
end
)";
constexpr std::uint64_t kMixedResumes = 300 + 300 + 2;

std::uint64_t charged(TempDir& dir, bool every) {
  ScriptConfig config;
  config.instruction_budget = UINT64_MAX;
  config.count_every_instruction = every;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write(every ? "every.lua" : "steps.lua", kMixedCoroutines));
  w.tick();
  testing::expect_no_errors(w.host());
  return w.host().scripts().at(0).instructions;
}

TEST(HostileScripts, TheBudgetChargesWhatCoroutinesRunWithinOneStepPerResume) {
  TempDir dir;
  // Counting every instruction, each thread's hook fires on each of them: what ran, plus at
  // most one instruction per resume or close (paid before it runs).
  const std::uint64_t exact = charged(dir, true);
  const std::uint64_t stepped = charged(dir, false);
  std::printf("counted every instruction: %llu; in steps: %llu (%llu resumes and closes)\n",
              static_cast<unsigned long long>(exact), static_cast<unsigned long long>(stepped),
              static_cast<unsigned long long>(kMixedResumes));
  EXPECT_GT(exact, 300u * 20 + 300u * 10) << "the coroutines' work was not counted";
  // In steps: never less than what ran, but for the main thread's last partial step (under
  // 1,000); a resume of r instructions pays at most 2r + 16, so never more than twice what ran
  // and 16 per resume or close.
  EXPECT_GE(stepped + 1000 + kMixedResumes, exact) << "coroutine instructions went uncharged";
  EXPECT_LE(stepped, 2 * exact + 16 * kMixedResumes);
}

// The wrappers keep Lua's own behaviour: values in and out of resume, yield and wrap, a wrapped
// coroutine's error with the caller's position prepended (as lcorolib's auxwrap does), a dead
// coroutine's message.
TEST(HostileScripts, WrappedCoroutineFunctionsBehaveAsLuaDefinesThem) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("wrap.lua", R"(-- line 1
local failing = coroutine.wrap(function()
  error("boom")
end)
function on_spawn()
  local ok, msg = pcall(function() return failing() end)
  halogen.log("failed", ok, msg)
  local add = coroutine.wrap(function(a, b) local c = coroutine.yield(a + b) return c * 2, "done" end)
  halogen.log("values", add(1, 2), add(5))
  halogen.log("finished wrap", pcall(add))
  local co = coroutine.create(function(x) local y = coroutine.yield(x * 3) return y + 1 end)
  halogen.log("resumed:", coroutine.resume(co, 7))
  halogen.log("resumed:", coroutine.resume(co, 1))
  halogen.log("resumed:", coroutine.resume(co))
  halogen.log("closed:", coroutine.close(co), coroutine.status(co))
  halogen.log("main thread:", coroutine.resume(coroutine.running()))
end)"));
  w.tick();
  testing::expect_no_errors(w.host());
  ASSERT_EQ(w.logged("failed").size(), 1u);
  const std::string failed = w.logged("failed")[0];
  EXPECT_NE(failed.find("failed false "), std::string::npos) << failed;
  EXPECT_NE(failed.find("wrap.lua:6: "), std::string::npos) << "the caller's position: " << failed;
  EXPECT_NE(failed.find("wrap.lua:3: boom"), std::string::npos) << failed;
  ASSERT_EQ(w.logged("values").size(), 1u);
  EXPECT_NE(w.logged("values")[0].find("values 3 10 done"), std::string::npos) << w.logged("values")[0];
  ASSERT_EQ(w.logged("finished wrap").size(), 1u);
  EXPECT_NE(w.logged("finished wrap")[0].find("finished wrap false cannot resume dead coroutine"), std::string::npos)
      << w.logged("finished wrap")[0];
  const std::vector<std::string> resumes = w.logged("resumed:");
  ASSERT_EQ(resumes.size(), 3u);
  EXPECT_NE(resumes[0].find("resumed: true 21"), std::string::npos) << resumes[0];
  EXPECT_NE(resumes[1].find("resumed: true 2"), std::string::npos) << resumes[1];
  EXPECT_NE(resumes[2].find("resumed: false cannot resume dead coroutine"), std::string::npos) << resumes[2];
  ASSERT_EQ(w.logged("closed:").size(), 1u);
  EXPECT_NE(w.logged("closed:")[0].find("closed: true dead"), std::string::npos) << w.logged("closed:")[0];
  ASSERT_EQ(w.logged("main thread:").size(), 1u);
  const std::string main_thread = w.logged("main thread:")[0];
  EXPECT_NE(main_thread.find("main thread: false cannot resume non-suspended coroutine"), std::string::npos) << main_thread;
}

}  // namespace
}  // namespace halogen::scripts
