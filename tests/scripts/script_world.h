// The test harness of the script suites: a world (registry, event queue, script host, the
// script system and the transform system on one scheduler) ticked the way the game loop does,
// a log sink the tests read, and a temporary folder for script files.
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/serial_executor.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/events.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/scripts/script_host.h"

namespace halogen::scripts::testing {

inline std::string example(const char* name) { return std::string(HALOGEN_SCRIPTS_LUA_DIR) + "/" + name; }

// A folder of its own for each test (and process: two checkouts may test at once), removed
// afterwards.
class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("halogen_scripts_tests." + std::to_string(::getpid())) /
           (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    std::filesystem::remove(dir_.parent_path(), ec);  // only once empty
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `name`; when it existed, its modification time moves one second past the old one,
  // so a rewrite is seen whatever the file system's timestamp resolution.
  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    const bool existed = std::filesystem::exists(p);
    const auto before = existed ? std::filesystem::last_write_time(p) : std::filesystem::file_time_type{};
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
    if (existed) std::filesystem::last_write_time(p, before + std::chrono::seconds(1));
    return p.string();
  }

 private:
  std::filesystem::path dir_;
};

class ScriptWorld {
 public:
  explicit ScriptWorld(ScriptConfig config = {}) {
    config.log = [this](std::string_view line) { log.emplace_back(line); };
    host_ = std::make_unique<ScriptHost>(registry, events, std::move(config));
    add_script_system(scheduler, *host_);
    scheduler.add_sync_point();  // as the sandbox's Game: the scripts' structural changes first
    gameplay::add_transform_system(scheduler);
  }

  ScriptHost& host() { return *host_; }

  // One game-loop tick: last tick's events become current, the systems run, the frame ends.
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      events.advance();
      scheduler.run_frame(registry, executor);
      registry.advance_frame();
    }
  }

  ecs::Entity entity(const std::string& name, gameplay::Transform t = {}) {
    const ecs::Entity e = registry.create();
    registry.emplace<gameplay::Transform>(e, t);
    registry.emplace<gameplay::WorldTransform>(e);
    registry.emplace<gameplay::NameComponent>(e, gameplay::NameComponent{name});
    return e;
  }
  ecs::Entity light(const std::string& name, render::LocalLightType type, gameplay::Transform t = {}) {
    const ecs::Entity e = entity(name, t);
    gameplay::LightComponent l;
    l.light.type = type;
    registry.emplace<gameplay::LightComponent>(e, l);
    return e;
  }
  void attach(ecs::Entity e, std::string path, std::map<std::string, std::string> params = {}) {
    registry.emplace<ScriptComponent>(e, ScriptComponent{std::move(path), std::move(params)});
  }

  // Lines the scripts logged that contain `text`.
  std::vector<std::string> logged(const std::string& text) const {
    std::vector<std::string> out;
    for (const std::string& line : log)
      if (line.find(text) != std::string::npos) out.push_back(line);
    return out;
  }

  const gameplay::LightComponent& light_of(ecs::Entity e) const { return registry.get<gameplay::LightComponent>(e); }

  ecs::Registry registry;
  gameplay::EventQueue events;
  ecs::Scheduler scheduler;
  ecs::SerialExecutor executor;
  std::vector<std::string> log;

 private:
  std::unique_ptr<ScriptHost> host_;
};

// Fails the test once per script error the host recorded, with its script, message and traceback.
inline void expect_no_errors(ScriptHost& host) {
  for (const ScriptError& e : host.errors()) ADD_FAILURE() << e.script << ": " << e.message << "\n" << e.traceback;
}

// The Lua handle of an entity, as scripts see it.
inline long long handle(ecs::Entity e) {
  return static_cast<long long>((std::uint64_t{e.generation} << 32) | e.index);
}

}  // namespace halogen::scripts::testing
