// Level hot reload without a window (sandbox/level_reload.h): a level file, the glTF it names
// and its script are written into a folder of their own and edited on disk; each poll of the
// reloader must either bring the edit in (the player kept where they stand) or, for a broken
// edit, keep the running level and name the file and the problem. ctest label `levels`.
#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "halogen/gameplay/components.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/level_reload.h"

namespace halogen::sandbox {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Status = ReloadResult::Status;

// A level folder the test edits: level.json, lamp.lua, and a copy of the example glTF level.
struct LevelFolder {
  fs::path dir;
  explicit LevelFolder(const std::string& name) : dir(fs::temp_directory_path() / ("halogen_reload_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(render::asset_path("levels/blockout.bin"), dir / "blockout.bin");
    fs::copy_file(render::asset_path("levels/blockout.gltf"), dir / "blockout.gltf");
  }
  ~LevelFolder() { fs::remove_all(dir); }
  std::string path(const char* file) const { return (dir / file).string(); }
  // Writes `text` into `file` and moves its modification time a second past what it was, so the
  // change shows whatever the file system's timestamp granularity.
  void write(const char* file, const std::string& text) const {
    const fs::path p = dir / file;
    const bool existed = fs::exists(p);
    const auto before = existed ? fs::last_write_time(p) : fs::file_time_type::clock::now();
    std::ofstream(p) << text;
    fs::last_write_time(p, before + std::chrono::seconds(1));
  }
};

// A floor, a named lamp and a level script; `lamp_intensity` and `extra` vary between edits.
std::string level_text(float lamp_intensity, const std::string& extra = "") {
  return R"({"gltf_level": "blockout.gltf", "player": {"position": [0, 0, 4]},
  "boxes": [{"name": "slab", "half_extents": [2, 0.1, 2], "position": [0, -0.1, 0]}],
  "lights": [{"name": "test lamp", "type": "point", "position": [0, 2, 0], "radius": 5, "intensity": )" +
         std::to_string(lamp_intensity) + R"(}],
  "scripts": ["lamp.lua"], "decals": {"set": ")" + render::asset_path("decals/decals.json") + R"("})" + extra + "}";
}

float lamp_intensity(const Game& game) {
  float intensity = -1.0f;
  game.level().registry->view<const gameplay::NameComponent, const gameplay::LightComponent>().each(
      [&](const gameplay::NameComponent& n, const gameplay::LightComponent& l) {
        if (n.name == "test lamp") intensity = l.light.intensity;
      });
  return intensity;
}

void expect_kept_and_named(const ReloadResult& r, const Game* before, const std::unique_ptr<Game>& game,
                           const std::string& file, const std::string& problem) {
  EXPECT_EQ(r.status, Status::failed) << r.message;
  EXPECT_EQ(game.get(), before) << "the running level was replaced by a broken one";
  EXPECT_NE(r.message.find(file), std::string::npos) << "'" << file << "' not in: " << r.message;
  EXPECT_NE(r.message.find(problem), std::string::npos) << "'" << problem << "' not in: " << r.message;
  EXPECT_NE(r.message.find("the running level is kept"), std::string::npos) << r.message;
}

TEST(LevelReload, AnEditOnDiskIsLiveAndThePlayerKeepsTheirPlace) {
  const LevelFolder folder("edit");
  folder.write("lamp.lua", "function on_update(dt) end\n");
  folder.write("level.json", level_text(1.0f));
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  auto game = std::make_unique<Game>(load_level(folder.path("level.json"), 1.0f), jobs);
  ReloadOptions options;
  options.check_every = 1;
  LevelReloader reloader(folder.path("level.json"), *game, options);
  // The watched files: the level, its glTF and the glTF's buffer, the script.
  std::vector<std::string> watched;
  for (const FileStamp& s : reloader.watched()) watched.push_back(fs::path(s.path).filename().string());
  for (const char* f : {"level.json", "blockout.gltf", "blockout.bin", "lamp.lua"})
    EXPECT_NE(std::find(watched.begin(), watched.end(), f), watched.end()) << f << " is not watched";

  gameplay::PlayerState where;
  where.position = {1.5f, 0.0f, 2.0f};
  where.yaw = 0.7f;
  where.pitch = -0.2f;
  where.flashlight_on = true;
  ASSERT_TRUE(jobs.run_main([&] {
                    game->tick();
                    game->resume_player(where);
                  }).ok());
  EXPECT_EQ(reloader.poll(game, jobs).status, Status::unchanged);
  EXPECT_EQ(lamp_intensity(*game), 1.0f);

  folder.write("level.json", level_text(3.0f));
  const Game* old = game.get();
  const ReloadResult r = reloader.poll(game, jobs);
  ASSERT_EQ(r.status, Status::reloaded) << r.message;
  EXPECT_NE(game.get(), old);
  EXPECT_EQ(lamp_intensity(*game), 3.0f) << "the edit is not live";
  ASSERT_EQ(r.changed.size(), 1u);
  EXPECT_EQ(fs::path(r.changed[0]).filename(), "level.json");
  const gameplay::PlayerState& now = game->player().state();
  EXPECT_EQ(now.position, where.position);
  EXPECT_EQ(now.yaw, where.yaw);
  EXPECT_EQ(now.pitch, where.pitch);
  EXPECT_TRUE(now.flashlight_on);
  EXPECT_TRUE(game->level().registry->get<gameplay::LightComponent>(game->flashlight()).enabled);
  EXPECT_EQ(reloader.poll(game, jobs).status, Status::unchanged) << "one edit, one reload";

  // The glTF the level names, edited: its lamp twice as bright.
  std::ifstream in(folder.path("blockout.gltf"));
  json gltf = json::parse(in);
  gltf["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"] = 500.0;
  folder.write("blockout.gltf", gltf.dump(1));
  ASSERT_EQ(reloader.poll(game, jobs).status, Status::reloaded);
  float lamp = -1.0f;
  game->level().registry->view<const gameplay::NameComponent, const gameplay::LightComponent>().each(
      [&](const gameplay::NameComponent& n, const gameplay::LightComponent& l) {
        if (n.name == "lamp") lamp = l.light.intensity;
      });
  EXPECT_FLOAT_EQ(lamp, 5.0f);
  EXPECT_EQ(game->player().state().position, where.position);
}

TEST(LevelReload, ABrokenEditIsReportedNamingTheFileAndTheLevelRunsOn) {
  const LevelFolder folder("broken");
  folder.write("lamp.lua", "function on_update(dt) end\n");
  folder.write("level.json", level_text(2.0f));
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  auto game = std::make_unique<Game>(load_level(folder.path("level.json"), 1.0f), jobs);
  ReloadOptions options;
  options.check_every = 1;
  LevelReloader reloader(folder.path("level.json"), *game, options);
  const Game* running = game.get();

  folder.write("level.json", "{\"gltf_level\": \"blockout.gltf\", \"boxes\": [");  // saved half-way
  expect_kept_and_named(reloader.poll(game, jobs), running, game, "level.json", "not valid JSON");
  EXPECT_EQ(reloader.poll(game, jobs).status, Status::unchanged) << "a broken edit is reported once";

  folder.write("level.json", level_text(2.0f, R"(, "models": [{"gltf": "crates.gltf"}])"));
  expect_kept_and_named(reloader.poll(game, jobs), running, game, "crates.gltf", "does not exist");

  folder.write("level.json", level_text(2.0f));
  folder.write("lamp.lua", "function on_update(dt)\n  local x = = 1\nend\n");
  expect_kept_and_named(reloader.poll(game, jobs), running, game, "lamp.lua", "syntax");

  folder.write("lamp.lua", "function on_update(dt) end\n");
  std::ifstream in(folder.path("blockout.gltf"));
  json gltf = json::parse(in);
  gltf["nodes"][0]["extras"] = {{"colour", "red"}};
  folder.write("blockout.gltf", gltf.dump(1));
  expect_kept_and_named(reloader.poll(game, jobs), running, game, "blockout.gltf", "unknown key 'colour'");
  EXPECT_EQ(lamp_intensity(*game), 2.0f);
  ASSERT_TRUE(jobs.run_main([&] { game->tick(); }).ok()) << "the kept level no longer runs";

  // The fix goes in.
  gltf["nodes"][0].erase("extras");
  folder.write("blockout.gltf", gltf.dump(1));
  const ReloadResult fixed = reloader.poll(game, jobs);
  EXPECT_EQ(fixed.status, Status::reloaded) << fixed.message;
  EXPECT_NE(game.get(), running);
  EXPECT_EQ(reloader.failures(), 4u);
  EXPECT_EQ(reloader.reloads(), 1u);
}

TEST(LevelReload, FilesAreLookedAtEveryNthPollOnly) {
  const LevelFolder folder("every");
  folder.write("lamp.lua", "function on_update(dt) end\n");
  folder.write("level.json", level_text(1.0f));
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  auto game = std::make_unique<Game>(load_level(folder.path("level.json"), 1.0f), jobs);
  ReloadOptions options;
  options.check_every = 4;
  LevelReloader reloader(folder.path("level.json"), *game, options);
  EXPECT_EQ(reloader.poll(game, jobs).status, Status::unchanged);  // poll 0 looks: nothing changed
  folder.write("level.json", level_text(4.0f));
  for (int i = 1; i < 4; ++i) EXPECT_EQ(reloader.poll(game, jobs).status, Status::unchanged) << "poll " << i;
  EXPECT_EQ(reloader.poll(game, jobs).status, Status::reloaded);  // poll 4 looks
  EXPECT_EQ(lamp_intensity(*game), 4.0f);
}

}  // namespace
}  // namespace halogen::sandbox
