// The sandbox: a runaway loop is stopped by the instruction budget, unbounded allocation by
// the memory cap, syntax errors and calls to missing API functions are reported with name,
// line and traceback; each failure disables its script alone and the tick completes.
// Nothing that reaches files or loads code is there.
#include <gtest/gtest.h>

#include "script_world.h"

namespace halogen::scripts {
namespace {

using testing::ScriptWorld;
using testing::TempDir;

// A script that proves it still runs: one log line per update.
constexpr const char* kHeartbeat = "function on_update() halogen.log('beat', halogen.tick()) end";

// The one error reported (an empty one, after a failure, when there is none).
const ScriptError& only_error(ScriptHost& host) {
  static const ScriptError none;
  EXPECT_EQ(host.errors().size(), 1u);
  return host.errors().empty() ? none : host.errors()[0];
}

TEST(ScriptSandbox, RunawayUpdateIsStoppedByTheBudgetReportedAndDisabledWhileOthersRun) {
  TempDir dir;
  ScriptConfig config;
  config.instruction_budget = 100'000;
  ScriptWorld w(config);
  const std::string runaway = dir.write("runaway.lua", R"(-- line 1
function on_update(dt)
  local n = 0
  while true do n = n + 1 end
end)");
  const ecs::Entity spinner = w.entity("spinner");
  w.attach(spinner, runaway);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  const ecs::Entity late = w.entity("late");
  w.attach(late, dir.write("after.lua", "function on_update() halogen.log('after', halogen.tick()) end"));
  w.tick(3);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::budget);
  EXPECT_EQ(e.script, runaway);
  EXPECT_EQ(e.entity, spinner);
  EXPECT_EQ(e.hook, "on_update");
  EXPECT_EQ(e.line, 4);
  EXPECT_NE(e.message.find("runaway.lua:4: instruction budget of 100000 exceeded"), std::string::npos) << e.message;
  EXPECT_NE(e.traceback.find("stack traceback:"), std::string::npos);
  EXPECT_NE(e.traceback.find("runaway.lua:4:"), std::string::npos) << e.traceback;
  EXPECT_EQ(e.tick, 1u);
  EXPECT_FALSE(w.host().enabled(spinner));
  // The scripts before and after it in run order ran every tick, the first one included.
  EXPECT_EQ(w.logged("beat").size(), 3u);
  EXPECT_EQ(w.logged("after").size(), 3u);
}

TEST(ScriptSandbox, PcallAndCoroutinesCannotEscapeTheBudget) {
  TempDir dir;
  ScriptConfig config;
  config.instruction_budget = 50'000;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("pcall.lua", R"(
function on_update()
  while true do pcall(function() while true do end end) end
end)"));
  w.host().add_level_script(dir.write("coroutines.lua", R"(
function on_update()
  while true do
    local co = coroutine.create(function() for i = 1, 40000 do end end)
    coroutine.resume(co)
  end
end)"));
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  w.tick(2);
  ASSERT_EQ(w.host().errors().size(), 2u);
  for (const ScriptError& e : w.host().errors()) EXPECT_EQ(e.kind, ErrorKind::budget) << e.script << ": " << e.message;
  EXPECT_FALSE(w.host().level_script_enabled(0));
  EXPECT_FALSE(w.host().level_script_enabled(1));
  EXPECT_EQ(w.logged("beat").size(), 2u);
}

TEST(ScriptSandbox, UnboundedTableGrowthHitsTheMemoryCapAndIsContained) {
  TempDir dir;
  ScriptConfig config;
  config.memory_limit = std::size_t{1} << 20;
  config.instruction_budget = 100'000'000;
  ScriptWorld w(config);
  const std::string hog = dir.write("hog.lua", R"(
hoard = {}
function on_update()
  for i = 1, math.maxinteger do hoard[i] = { i } end
end)");
  w.host().add_level_script(hog);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::memory);
  EXPECT_EQ(e.script, hog);
  EXPECT_EQ(e.hook, "on_update");
  EXPECT_EQ(e.line, 4);
  EXPECT_NE(e.message.find("memory cap of 1048576 bytes reached"), std::string::npos) << e.message;
  EXPECT_NE(e.traceback.find("hog.lua:4:"), std::string::npos) << e.traceback;
  EXPECT_FALSE(w.host().level_script_enabled(0));
  EXPECT_EQ(w.logged("beat").size(), 2u);
}

TEST(ScriptSandbox, UnboundedStringConcatenationHitsTheMemoryCap) {
  TempDir dir;
  ScriptConfig config;
  config.memory_limit = std::size_t{2} << 20;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("concat.lua", R"(
function on_spawn()
  local s = "x"
  while true do s = s .. s end
end)"));
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::memory);
  EXPECT_EQ(e.hook, "on_spawn");
  EXPECT_EQ(e.line, 4);
  EXPECT_NE(e.traceback.find("concat.lua:4:"), std::string::npos) << e.traceback;
  EXPECT_EQ(w.logged("beat").size(), 2u);
}

TEST(ScriptSandbox, AMemoryErrorCaughtByPcallStillDisablesTheScript) {
  TempDir dir;
  ScriptConfig config;
  config.memory_limit = std::size_t{1} << 20;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("swallow.lua", R"(
function on_update()
  local ok = pcall(function() local s = "x" while true do s = s .. s end end)
  halogen.log("survived", ok)
end)"));
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::memory);
  EXPECT_TRUE(w.logged("survived").empty());
  EXPECT_FALSE(w.host().level_script_enabled(0));
}

TEST(ScriptSandbox, SyntaxErrorIsReportedWithNameAndLineAtLoad) {
  TempDir dir;
  ScriptWorld w;
  const std::string broken = dir.write("broken.lua", "function on_update()\n  local x = 1\n  x = = 2\nend\n");
  const ecs::Entity e = w.entity("e");
  w.attach(e, broken);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  ::testing::internal::CaptureStderr();
  w.tick();
  const std::string stderr_text = ::testing::internal::GetCapturedStderr();
  const ScriptError& err = only_error(w.host());
  EXPECT_EQ(err.kind, ErrorKind::syntax);
  EXPECT_EQ(err.hook, "load");
  EXPECT_EQ(err.line, 3);
  EXPECT_EQ(err.script, broken);
  EXPECT_NE(err.message.find("broken.lua:3:"), std::string::npos) << err.message;
  EXPECT_FALSE(w.host().enabled(e));
  // Also on stderr, with the script's name and line.
  EXPECT_NE(stderr_text.find("syntax error in " + broken), std::string::npos) << stderr_text;
  EXPECT_NE(stderr_text.find("line 3"), std::string::npos);
  EXPECT_EQ(w.logged("beat").size(), 1u);
}

TEST(ScriptSandbox, BinaryChunksAreRefused) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("binary.lua", std::string("\x1bLua\x54\x00", 6)));
  w.tick();
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::syntax);
  EXPECT_NE(e.message.find("binary chunk"), std::string::npos) << e.message;
}

TEST(ScriptSandbox, CallingAMissingApiFunctionIsContainedWithATraceback) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("nope.lua", R"(
local function helper()
  halogen.nope()
end
function on_update() helper() end)");
  w.host().add_level_script(path);
  w.host().add_level_script(dir.write("heartbeat.lua", kHeartbeat));
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::runtime);
  EXPECT_EQ(e.hook, "on_update");
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.message.find("nope.lua:3: halogen.nope is not part of the scripting API"), std::string::npos) << e.message;
  // The traceback goes through helper and on_update.
  EXPECT_NE(e.traceback.find("nope.lua:3: in"), std::string::npos) << e.traceback;
  EXPECT_NE(e.traceback.find("nope.lua:5: in"), std::string::npos) << e.traceback;
  EXPECT_EQ(w.logged("beat").size(), 2u);
}

TEST(ScriptSandbox, FilesystemProcessAndCodeLoadingLibrariesAreAbsent) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("probe.lua", R"(
function on_spawn()
  halogen.log("absent", type(io), type(os), type(require), type(package), type(debug), type(load), type(loadfile),
              type(dofile))
  halogen.log("present", type(string.format), type(table.insert), type(math.sqrt), type(utf8.char),
              type(coroutine.wrap), type(pcall), type(setmetatable))
  local ok, err = pcall(function() return io.open("/etc/passwd") end)
  halogen.log("io.open", ok)
end)"));
  w.tick();
  EXPECT_TRUE(w.host().errors().empty());
  EXPECT_EQ(w.logged("absent nil nil nil nil nil nil nil nil").size(), 1u) << (w.log.empty() ? "" : w.log[0]);
  EXPECT_EQ(w.logged("present function function function function function function function").size(), 1u);
  EXPECT_EQ(w.logged("io.open false").size(), 1u);
}

TEST(ScriptSandbox, AnErrorInOnSpawnDisablesOnlyThatScript) {
  TempDir dir;
  ScriptWorld w;
  const std::string path = dir.write("fail.lua", R"(
function on_spawn() if params.fail == "yes" then error("refusing to start") end end
function on_update() halogen.log("update", params.fail) end)");
  const ecs::Entity bad = w.entity("bad");
  const ecs::Entity good = w.entity("good");
  w.attach(bad, path, {{"fail", "yes"}});
  w.attach(good, path, {{"fail", "no"}});
  w.tick(2);
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.hook, "on_spawn");
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.entity, bad);
  EXPECT_NE(e.message.find("refusing to start"), std::string::npos);
  EXPECT_FALSE(w.host().enabled(bad));
  EXPECT_TRUE(w.host().enabled(good));
  EXPECT_EQ(w.logged("update no").size(), 2u);
  EXPECT_TRUE(w.logged("update yes").empty());
}

TEST(ScriptSandbox, AMissingFileIsReported) {
  ScriptWorld w;
  w.host().add_level_script("/nonexistent/halogen/missing.lua");
  w.tick();
  const ScriptError& e = only_error(w.host());
  EXPECT_EQ(e.kind, ErrorKind::file);
  EXPECT_EQ(e.script, "/nonexistent/halogen/missing.lua");
}

TEST(ScriptSandbox, ClearErrorsEmptiesTheList) {
  ScriptWorld w;
  w.host().add_level_script("/nonexistent/halogen/missing.lua");
  w.tick();
  EXPECT_EQ(w.host().errors().size(), 1u);
  w.host().clear_errors();
  EXPECT_TRUE(w.host().errors().empty());
}

}  // namespace
}  // namespace halogen::scripts
