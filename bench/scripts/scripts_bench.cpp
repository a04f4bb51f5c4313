// The script system's cost per simulation tick (ScriptHost::run through the ECS scheduler on
// the calling thread), for the example level of the issue: 20 alarm + 50 flicker + 1 light
// switch + 1 decal spray, with a "use" and a "hit" event every 60 ticks. Beside it, in the
// same run: the same 72 instances running an empty on_update (the per-call floor of Lua), and
// the system with no scripts. Figures and the exact command: docs/scripts.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/serial_executor.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/events.h"
#include "halogen/scripts/script_host.h"

namespace {

using namespace halogen;

std::string example(const char* name) { return std::string(HALOGEN_SCRIPTS_LUA_DIR) + "/" + name; }
// append, not operator+: g++ 12 sees a false -Wrestrict overlap in "literal" + std::string.
std::string numbered(const char* prefix, int i) { return std::string(prefix).append(std::to_string(i)); }

struct Level {
  ecs::Registry registry;
  gameplay::EventQueue events;
  ecs::Scheduler scheduler;
  ecs::SerialExecutor executor;
  std::unique_ptr<scripts::ScriptHost> host;
  ecs::Entity wall = ecs::null_entity;
  ecs::Entity light_switch = ecs::null_entity;
  std::uint64_t ticks = 0;

  explicit Level(std::uint32_t reload_check_interval) {
    scripts::ScriptConfig config;
    config.level_seed = 1;
    config.reload_check_interval = reload_check_interval;
    config.log = [](std::string_view) {};
    host = std::make_unique<scripts::ScriptHost>(registry, events, config);
    scripts::add_script_system(scheduler, *host);
  }

  ecs::Entity entity(const std::string& name, bool light, render::LocalLightType type) {
    const ecs::Entity e = registry.create();
    registry.emplace<gameplay::Transform>(e);
    registry.emplace<gameplay::WorldTransform>(e);
    registry.emplace<gameplay::NameComponent>(e, gameplay::NameComponent{name});
    if (light) {
      gameplay::LightComponent l;
      l.light.type = type;
      registry.emplace<gameplay::LightComponent>(e, l);
    }
    return e;
  }

  void examples() {
    for (int i = 0; i < 20; ++i)
      registry.emplace<scripts::ScriptComponent>(entity(numbered("alarm", i), true, render::LocalLightType::spot),
                                                 scripts::ScriptComponent{example("alarm.lua"), {}});
    for (int i = 0; i < 50; ++i)
      registry.emplace<scripts::ScriptComponent>(entity(numbered("tube", i), true, render::LocalLightType::point),
                                                 scripts::ScriptComponent{example("flicker.lua"), {}});
    light_switch = entity("switch", false, render::LocalLightType::point);
    registry.emplace<scripts::ScriptComponent>(light_switch,
                                               scripts::ScriptComponent{example("light_switch.lua"), {{"lights", "tube0,tube1"}}});
    wall = entity("wall", false, render::LocalLightType::point);
    registry.emplace<scripts::ScriptComponent>(entity("spray", false, render::LocalLightType::point),
                                               scripts::ScriptComponent{example("decal_spray.lua"), {{"wall", "wall"}}});
  }

  void empty(const std::string& path) {
    for (int i = 0; i < 72; ++i)
      registry.emplace<scripts::ScriptComponent>(entity(numbered("e", i), true, render::LocalLightType::point),
                                                 scripts::ScriptComponent{path, {}});
  }

  void tick() {
    if (ticks % 60 == 30 && !is_null(light_switch)) {
      gameplay::Event use;
      use.name = "use";
      use.entity = light_switch;
      events.raise(use);
      gameplay::Event hit;
      hit.name = "hit";
      hit.entity = wall;
      hit.position = glm::vec3(1, 2, 3);
      hit.normal = glm::vec3(0, 0, 1);
      events.raise(hit);
    }
    events.advance();
    scheduler.run_frame(registry, executor);
    registry.advance_frame();
    ++ticks;
  }
};

void run(benchmark::State& state, Level& level) {
  for (int i = 0; i < 120; ++i) level.tick();  // loaded and warm
  for (auto _ : state) level.tick();
  if (!level.host->errors().empty()) state.SkipWithError(level.host->errors()[0].message.c_str());
  state.counters["scripts"] = static_cast<double>(level.host->scripts().size());
}

void BM_ScriptTick_Examples(benchmark::State& state) {
  Level level(static_cast<std::uint32_t>(state.range(0)));
  level.examples();
  run(state, level);
}
BENCHMARK(BM_ScriptTick_Examples)->Arg(30)->Arg(0)->ArgName("reload_check")->Unit(benchmark::kMicrosecond);

void BM_ScriptTick_EmptyUpdate72(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / numbered("halogen_scripts_bench_empty.", ::getpid())).string() + ".lua";
  std::ofstream(path) << "function on_update(dt) end\n";
  Level level(0);
  level.empty(path);
  run(state, level);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ScriptTick_EmptyUpdate72)->Unit(benchmark::kMicrosecond);

void BM_ScriptTick_NoScripts(benchmark::State& state) {
  Level level(0);
  run(state, level);
}
BENCHMARK(BM_ScriptTick_NoScripts)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
