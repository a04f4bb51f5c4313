// libFuzzer harness of the Lua API: the input is a level script, run for three ticks in a world
// of a few named entities (a light, a spot, a crate the level marks destroyable) with a small
// budget, memory cap and deadline. A script may fail (and be disabled); the host, the ECS and
// the process must not (a crash, a sanitizer report, an exception out of the tick, a hang).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_support.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/serial_executor.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/events.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/scripts/script_host.h"

namespace {

using namespace halogen;

ecs::Entity named(ecs::Registry& r, const char* name) {
  const ecs::Entity e = r.create();
  r.emplace<gameplay::Transform>(e);
  r.emplace<gameplay::WorldTransform>(e);
  r.emplace<gameplay::NameComponent>(e, gameplay::NameComponent{name});
  return e;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = fuzz::scratch() / "fuzz.lua";
  fuzz::write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
  ecs::Registry registry;
  gameplay::EventQueue events;
  ecs::Scheduler scheduler;
  ecs::SerialExecutor executor;
  scripts::ScriptConfig config;
  config.instruction_budget = 200'000;
  config.memory_limit = std::size_t{2} << 20;
  config.call_deadline = std::chrono::milliseconds(200);
  config.spawn_reserve = 8;
  config.decal_kinds = 2;
  config.log = [](std::string_view) {};
  auto host = std::make_unique<scripts::ScriptHost>(registry, events, config);
  scripts::add_script_system(scheduler, *host);
  gameplay::add_transform_system(scheduler);
  const ecs::Entity lamp = named(registry, "lamp");
  registry.emplace<gameplay::LightComponent>(lamp);
  const ecs::Entity spot = named(registry, "spot");
  gameplay::LightComponent s;
  s.light.type = render::LocalLightType::spot;
  registry.emplace<gameplay::LightComponent>(spot, s);
  registry.emplace<scripts::ScriptDestroyable>(named(registry, "crate"));
  named(registry, "player");
  host->add_level_script(file.string());
  registry.emplace<scripts::ScriptComponent>(lamp, scripts::ScriptComponent{file.string(), {{"k", "v"}}});
  for (int i = 0; i < 3; ++i) {
    events.advance();
    scheduler.run_frame(registry, executor);
    registry.advance_frame();
  }
  return 0;
}
