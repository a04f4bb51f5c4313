// halogen.spawn_emitter, set_emitter, start_emitter, stop_emitter and get_emitter (label
// `scripts`, and `particles`): the settings by name over a preset, changes applied whole or not at
// all, the caps on emitters and particles with their errors, and the emitters the particle system
// then runs.
#include <gtest/gtest.h>

#include "halogen/gameplay/particles.h"
#include "halogen/spu_jobs/scheduler.h"
#include "script_world.h"

namespace halogen::scripts {
namespace {

using gameplay::ParticleBlend;
using gameplay::ParticleEmitterComponent;
using testing::expect_no_errors;
using testing::ScriptWorld;
using testing::TempDir;

TEST(ScriptParticles, SpawnEmitterTakesAPresetAndFieldsOverItAndTheSystemRunsIt) {
  TempDir dir;
  ScriptWorld w;
  // The particle system between the script ticks, on the job system it needs.
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  gameplay::ParticleSystem particles;
  w.host().add_level_script(dir.write("vent.lua", R"(
    function on_spawn()
      vent = halogen.spawn_emitter({ preset = "steam", position = { 1, 0, -2 }, rate = 30, color_start = { 1, 0.5, 0.25, 0.8 },
                                     velocity = { x = 0, y = 2, z = 0 }, blend = "additive", lit = false, name = "vent" })
    end
    function on_update(dt)
      if halogen.tick() == 30 then
        local g = halogen.get_emitter(vent)
        halogen.log("live", g.live > 0, g.emitted, g.emitting, g.rate)
      end
    end)"));
  for (int t = 0; t < 30; ++t) {
    w.tick();
    ASSERT_TRUE(jobs.run_main([&] { particles.update(jobs, w.registry, 1.0f / 60.0f); }).ok());
  }
  expect_no_errors(w.host());
  ASSERT_EQ(w.registry.size<ParticleEmitterComponent>(), 1u);
  w.registry.view<const ParticleEmitterComponent, const gameplay::Transform>().each(
      [&](ecs::Entity, const ParticleEmitterComponent& p, const gameplay::Transform& t) {
        const gameplay::ParticleEmitterSettings steam = gameplay::emitter_preset("steam", "test");
        EXPECT_EQ(t.position, glm::dvec3(1, 0, -2));
        EXPECT_EQ(p.settings.rate, 30.0f);
        EXPECT_EQ(p.settings.lifetime, steam.lifetime);  // the preset's, where no field is given
        EXPECT_EQ(p.settings.color_start, glm::vec4(1.0f, 0.5f, 0.25f, 0.8f));
        EXPECT_EQ(p.settings.velocity, glm::vec3(0.0f, 2.0f, 0.0f));
        EXPECT_EQ(p.settings.blend, ParticleBlend::additive);
        EXPECT_FALSE(p.settings.lit);
        EXPECT_GT(p.particles.size(), 0u);
      });
  ASSERT_EQ(w.logged("live").size(), 1u);
  EXPECT_NE(w.logged("live")[0].find("live true"), std::string::npos) << w.logged("live")[0];
  EXPECT_NE(w.logged("live")[0].find("true 30.0"), std::string::npos) << w.logged("live")[0];
}

TEST(ScriptParticles, SetEmitterIsAppliedWholeOrNotAtAllAndStopAndStartSwitchIt) {
  TempDir dir;
  ScriptWorld w;
  w.host().add_level_script(dir.write("set.lua", R"(
    function on_spawn()
      e = halogen.spawn_emitter({ position = { 0, 1, 0 }, rate = 10, lifetime = 2 })
    end
    function on_update(dt)
      local t = halogen.tick()
      if t == 2 then
        halogen.set_emitter(e, { rate = 40, size_end = 0.5, position = { 0, 3, 0 } })
        local ok, err = pcall(halogen.set_emitter, e, { rate = 99, lifetime = -1 })
        halogen.log("bad", ok, err)
        ok, err = pcall(halogen.set_emitter, e, { sprite = "teapot" })
        halogen.log("sprite", ok, err)
        ok, err = pcall(halogen.set_emitter, e, { rate = "fast" })
        halogen.log("text", ok, err)
        halogen.stop_emitter(e)
        halogen.log("stopped", halogen.get_emitter(e).emitting)
      elseif t == 3 then
        halogen.start_emitter(e)
        halogen.log("started", halogen.get_emitter(e).emitting)
      end
    end)"));
  w.tick(3);
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("bad false halogen.set_emitter: lifetime is -1.000000, outside 0.000100..600.000000").size(), 1u)
      << (w.logged("bad").empty() ? "" : w.logged("bad")[0]);
  EXPECT_EQ(w.logged("sprite false halogen.set_emitter: sprite: expected soft, smoke, spark or flash, got \"teapot\"").size(),
            1u);
  EXPECT_EQ(w.logged("text false halogen.set_emitter: rate: expected a number or numbers").size(), 1u);
  EXPECT_EQ(w.logged("stopped false").size(), 1u);
  EXPECT_EQ(w.logged("started true").size(), 1u);
  w.registry.view<const ParticleEmitterComponent, const gameplay::Transform>().each(
      [&](ecs::Entity, const ParticleEmitterComponent& p, const gameplay::Transform& t) {
        EXPECT_EQ(p.settings.rate, 40.0f);  // the failed calls changed nothing
        EXPECT_EQ(p.settings.lifetime, 2.0f);
        EXPECT_EQ(p.settings.size_end, 0.5f);
        EXPECT_EQ(t.position, glm::dvec3(0, 3, 0));
        EXPECT_TRUE(p.emitting);
        EXPECT_FALSE(p.started);  // its burst comes again
      });
}

TEST(ScriptParticles, TheCapsOnEmittersAndParticlesAreClearErrorsAndTenMillionIsRefused) {
  TempDir dir;
  ScriptConfig config;
  config.max_emitters = 3;
  config.max_emitter_particles = 500;
  config.max_script_particles = 1000;
  ScriptWorld w(config);
  w.host().add_level_script(dir.write("caps.lua", R"(
    function on_spawn()
      local ok, err = pcall(halogen.spawn_emitter, { max_particles = 10000000 })
      halogen.log("huge", ok, err)
      ok, err = pcall(halogen.spawn_emitter, { max_particles = 600 })
      halogen.log("one", ok, err)
      for i = 1, 2 do halogen.spawn_emitter({ max_particles = 400 }) end
      ok, err = pcall(halogen.spawn_emitter, { max_particles = 300 })
      halogen.log("total", ok, err)
      halogen.spawn_emitter({ max_particles = 100 })
      ok, err = pcall(halogen.spawn_emitter, { max_particles = 10 })
      halogen.log("count", ok, err)
      ok, err = pcall(halogen.spawn_emitter, { velocity = { 0, 0 / 0, 0 } })
      halogen.log("nan", ok, err)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_EQ(w.logged("huge false halogen.spawn_emitter: max_particles is 10000000, outside 1..100000").size(), 1u)
      << (w.logged("huge").empty() ? "" : w.logged("huge")[0]);
  EXPECT_EQ(w.logged("one false halogen.spawn_emitter: max_particles is 600, above the scripts' cap of 500 per emitter").size(),
            1u);
  EXPECT_EQ(w.logged("total false halogen.spawn_emitter: 300 more particles would make 1100 for the scripts' emitters, "
                     "above their cap of 1000").size(),
            1u);
  EXPECT_EQ(w.logged("count false halogen.spawn_emitter: 3 emitters spawned by scripts are alive, the cap").size(), 1u);
  EXPECT_EQ(w.logged("nan false halogen.spawn_emitter: velocity").size(), 1u);
  w.tick();
  EXPECT_EQ(w.registry.size<ParticleEmitterComponent>(), 3u);
}

TEST(ScriptParticles, TheLevelsEmittersCanBeSwitchedAndAnEntityWithoutOneIsAnError) {
  TempDir dir;
  ScriptWorld w;
  const ecs::Entity vent = w.entity("vent");
  w.registry.emplace<ParticleEmitterComponent>(vent);
  w.entity("crate");
  w.host().add_level_script(dir.write("valve.lua", R"(
    function on_spawn()
      halogen.stop_emitter(halogen.find("vent"))
      local ok, err = pcall(halogen.stop_emitter, halogen.find("crate"))
      halogen.log("crate", ok, err)
    end)"));
  w.tick();
  expect_no_errors(w.host());
  EXPECT_FALSE(w.registry.get<ParticleEmitterComponent>(vent).emitting);
  ASSERT_EQ(w.logged("crate false halogen.stop_emitter: entity(").size(), 1u);
  EXPECT_NE(w.logged("crate")[0].find("has no particle emitter"), std::string::npos);
}

}  // namespace
}  // namespace halogen::scripts
