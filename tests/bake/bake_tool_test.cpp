// halogen_bake (tools/bake_level.cpp) end to end: a scene without probes gets the automatic grid
// and its file, its boxes their lightmaps, a second run finds both up to date, a changed light
// rebakes both, listed probes are used, bad probe lists are named; and the default level's
// committed probe file is current.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "halogen/bake/level_bake.h"
#include "halogen/bake/probe_file.h"

namespace halogen::bake {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = 0;
  std::string output;
};

ToolRun run_tool(const std::string& args) {
  const std::string command = std::string(HALOGEN_BAKE_TOOL) + " --no-progress " + args + " 2>&1";
  ToolRun r;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, p)) r.output += buffer;
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void write_file(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

const char* kScene = R"({
  "boxes": [ {"half_extents": [4, 0.1, 4], "position": [0, -0.1, 0]},
             {"half_extents": [0.5, 1, 0.5], "position": [1, 1, 0], "color": [0.8, 0.3, 0.2]} ],
  "lights": [ {"type": "point", "position": [0, 2, 1], "radius": 5, "intensity": 2 } ],
  "suns": [ {"direction": [0.3, -1, 0.2], "intensity": 1} ],
  "sky": {}
})";

TEST(BakeTool, BakesAGridForASceneWithoutProbesThenFindsItUpToDateAndRebakesWhenALightChanges) {
  const fs::path dir = fs::temp_directory_path() / "halogen_bake_tool";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scene = dir / "small.json";
  write_file(scene, kScene);
  const std::string args = scene.string() + " --samples 64 --bounces 1 --spacing 2 --lightmap-samples 4 --texels-per-metre 2";
  const ToolRun first = run_tool(args);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("lists no probes: an automatic grid of"), std::string::npos) << first.output;
  const auto file = read_probe_file((dir / "small.probes.json").string());
  ASSERT_TRUE(file.has_value());
  EXPECT_GT(file->probes.size(), 4u);
  EXPECT_FALSE(fs::exists(dir / "small.probes.json.partial"));
  EXPECT_NE(first.output.find("baked 12 charts"), std::string::npos) << "two boxes, six faces each: " << first.output;
  EXPECT_TRUE(fs::exists(dir / "small.lightmap.json"));
  EXPECT_TRUE(fs::exists(dir / "small.lightmap_0.exr"));
  const auto lightmap_hash = read_lightmap_hash((dir / "small").string());
  ASSERT_TRUE(lightmap_hash.has_value());

  const ToolRun second = run_tool(args);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("small.probes.json is up to date"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("small.lightmap.json is up to date"), std::string::npos) << second.output;

  std::string brighter = kScene;
  brighter.replace(brighter.find("\"intensity\": 2"), 14, "\"intensity\": 3");
  write_file(scene, brighter);
  const ToolRun third = run_tool(args);
  ASSERT_EQ(third.status, 0) << third.output;
  EXPECT_NE(third.output.find("baked"), std::string::npos) << third.output;
  EXPECT_NE(read_probe_file((dir / "small.probes.json").string())->content_hash, file->content_hash);
  EXPECT_NE(read_lightmap_hash((dir / "small").string()), lightmap_hash) << "the lightmaps were not rebaked";
}

TEST(BakeTool, UsesTheListedProbesAndNamesABadEntry) {
  const fs::path dir = fs::temp_directory_path() / "halogen_bake_tool_listed";
  fs::create_directories(dir);
  std::string listed = kScene;
  listed.insert(listed.rfind('}'), R"(, "probes": [[0, 1, 0], [1, 2, 2]])");
  write_file(dir / "listed.json", listed);
  const ToolRun ok = run_tool((dir / "listed.json").string() + " --samples 16 --force --no-lightmaps");
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("2 probes listed"), std::string::npos) << ok.output;
  EXPECT_EQ(read_probe_file((dir / "listed.probes.json").string())->probes.size(), 2u);

  std::string bad = kScene;
  bad.insert(bad.rfind('}'), R"(, "probes": [[0, 1, 0], [1, "up"]])");
  write_file(dir / "bad.json", bad);
  const ToolRun refused = run_tool((dir / "bad.json").string());
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.output.find("probes[1]: expected [x, y, z]"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "bad.probes.json"));
}

TEST(BakeTool, TheDefaultLevelsCommittedProbeFileMatchesTheLevelsContent) {
  const std::string level = std::string(HALOGEN_ASSET_DIR) + "/levels/industrial.json";
  const LevelBake b = prepare_level_bake(level, level_probe_settings());
  const auto file = read_probe_file(b.probe_file);
  ASSERT_TRUE(file.has_value()) << b.probe_file << " is missing: run build/tools/halogen_bake " << level;
  EXPECT_EQ(hash_hex(file->content_hash), hash_hex(b.content_hash))
      << "the level changed since its probes were baked: run build/tools/halogen_bake " << level;
  EXPECT_EQ(file->probes.size(), b.positions.size());
}

}  // namespace
}  // namespace halogen::bake
