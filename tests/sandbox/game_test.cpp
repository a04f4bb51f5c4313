// The sandbox game as a whole, without rendering: the demo replay through the level (player,
// collision, scripts, paths, skinning, decals), deterministic for any worker count; replay
// files round-trip and bad ones are refused with the file and the problem named.
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/ecs/view.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/particles.h"
#include "halogen/render/vk_check.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/replay.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::sandbox {
namespace {

struct DemoRun {
  gameplay::PlayerState player;
  std::vector<float> light_intensities;  // every light, entity order
  std::vector<uint8_t> lights_enabled;
  std::size_t decals = 0;
  int ticks_inside_geometry = 0;
  std::size_t script_errors = 0;
  float min_z = 1e9f;
  bool flashlight_on = false;
  glm::vec3 fox{0.0f};
};

DemoRun run_demo(uint32_t workers) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler jobs(config);
  Game game(load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f), jobs);
  const Replay replay = load_replay(render::asset_path("replays/demo.hreplay"));
  DemoRun run;
  const jobs::JobStatus status = jobs.run_main([&] {
    for (const gameplay::PlayerInput& in : replay.inputs) {
      game.tick(in);
      const gameplay::Capsule c = gameplay::player_capsule(game.player().settings(), game.player().state().position,
                                                           game.player().state().crouched);
      if (game.collision().overlap_capsule(c)) ++run.ticks_inside_geometry;
      run.min_z = std::min(run.min_z, game.player().state().position.z);
    }
  });
  EXPECT_TRUE(status.ok()) << status.message;
  ecs::Registry& r = *game.level().registry;
  run.player = game.player().state();
  r.view<const gameplay::LightComponent>().each([&](const gameplay::LightComponent& l) {
    run.light_intensities.push_back(l.light.intensity);
    run.lights_enabled.push_back(l.enabled ? 1 : 0);
  });
  r.view<const gameplay::DecalComponent>().each([&](const gameplay::DecalComponent&) { ++run.decals; });
  run.script_errors = game.scripts().errors().size();
  run.flashlight_on = r.get<gameplay::LightComponent>(game.flashlight()).enabled;
  r.view<const gameplay::NameComponent, const gameplay::Transform>().each(
      [&](const gameplay::NameComponent& n, const gameplay::Transform& t) {
        if (n.name == "fox_courtyard") run.fox = t.position;
      });
  return run;
}

TEST(Game, DemoReplayWalksIntoTheHallShootingWithoutEverEnteringGeometry) {
  const DemoRun run = run_demo(2);
  EXPECT_EQ(run.ticks_inside_geometry, 0);
  EXPECT_LT(run.min_z, -8.0f) << "the player never got into the hall";
  EXPECT_GT(run.player.position.y, -0.01f) << "fell through the floor";
  EXPECT_TRUE(run.flashlight_on);
  EXPECT_GT(run.decals, 5u) << "neither the shots nor the spray script left decals";
  EXPECT_EQ(run.script_errors, 0u);
  EXPECT_GE(run.light_intensities.size(), 100u + 1u);  // the level's 107 and the flashlight
  EXPECT_NE(run.fox, glm::vec3(0.0f));
}

TEST(Game, DemoReplayIsBitIdenticalForOneAndTwoWorkers) {
  const DemoRun a = run_demo(1);
  const DemoRun b = run_demo(2);
  EXPECT_EQ(std::memcmp(&a.player.position, &b.player.position, sizeof a.player.position), 0);
  EXPECT_EQ(a.player.yaw, b.player.yaw);
  EXPECT_EQ(a.player.pitch, b.player.pitch);
  EXPECT_EQ(a.light_intensities, b.light_intensities);  // flickering tubes: seeded, not clocked
  EXPECT_EQ(a.lights_enabled, b.lights_enabled);
  EXPECT_EQ(a.decals, b.decals);
  EXPECT_EQ(a.fox, b.fox);
}

TEST(Game, UsingTheSwitchByTheDoorTogglesTheLightsUnderTheCatwalk) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f), jobs);
  ecs::Registry& r = *game.level().registry;
  auto catwalk_lights_on = [&] {
    int on = 0, total = 0;
    r.view<const gameplay::NameComponent, const gameplay::LightComponent>().each(
        [&](const gameplay::NameComponent& n, const gameplay::LightComponent& l) {
          if (n.name.rfind("under_catwalk_", 0) != 0) return;
          ++total;
          on += l.enabled ? 1 : 0;
        });
    EXPECT_EQ(total, 8);
    return on;
  };
  ASSERT_TRUE(jobs.run_main([&] {
                    game.tick();  // scripts load
                    ASSERT_EQ(catwalk_lights_on(), 8);
                    // In the hall, facing the switch on the front wall (yaw pi looks down +Z).
                    game.place_player({2.6f, 0.0f, -7.0f}, 3.14159265f, -0.39f);
                    gameplay::PlayerInput use;
                    use.use = true;
                    game.tick(use);  // the use ray hits the switch: a "use" event
                    for (int i = 0; i < 3; ++i) game.tick();  // the switch script sees it next tick
                    EXPECT_EQ(catwalk_lights_on(), 0) << "the switch did not turn the lights off";
                    game.tick(gameplay::PlayerInput{});
                    game.tick(use);  // press again: back on
                    for (int i = 0; i < 3; ++i) game.tick();
                    EXPECT_EQ(catwalk_lights_on(), 8);
                    EXPECT_TRUE(game.scripts().errors().empty());
                  }).ok());
}

// A level's "decals": the set's kinds, the kind a shot leaves, placed decals as entities that
// live forever; bad entries are refused naming the level file, the entry and the problem.
TEST(Level, DecalsKeyLoadsTheSetAndPlacesDecals) {
  const Level industrial = load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f);
  ASSERT_EQ(industrial.decals.kinds.size(), 4u);
  EXPECT_EQ(industrial.impact_decal, static_cast<uint32_t>(industrial.decals.find("bullet_hole")));
  std::size_t placed = 0, posters = 0;
  industrial.registry->view<const gameplay::DecalComponent>().each([&](const gameplay::DecalComponent& d) {
    ++placed;
    posters += d.material == static_cast<uint32_t>(industrial.decals.find("poster")) ? 1 : 0;
    EXPECT_EQ(d.lifetime, 0.0f);
    EXPECT_LT(d.material, 4u);
  });
  EXPECT_EQ(placed, 12u);
  EXPECT_EQ(posters, 4u);

  const render::LoadedScene scene = render::load_scene_file(render::asset_path("scenes/sun_courtyard.json"));
  const std::string set = R"("set": "../decals/decals.json")";
  const Level ok = make_level(scene, 1.0f, R"({"decals": {)" + set +
                                               R"(, "placed": [{"kind": "stain", "position": [1, 0, 2], "normal": [0, 1, 0], "size": [2, 1]}]}})");
  std::size_t stains = 0;
  ok.registry->view<const gameplay::Transform, const gameplay::DecalComponent>().each(
      [&](const gameplay::Transform& t, const gameplay::DecalComponent& d) {
        ++stains;
        EXPECT_EQ(t.position, glm::dvec3(1, 0, 2));
        EXPECT_EQ(d.size, glm::vec2(2, 1));
        EXPECT_FLOAT_EQ(d.depth, 0.2f);
      });
  EXPECT_EQ(stains, 1u);
  auto expect_error = [&](const std::string& level_json, const std::string& needle) {
    try {
      make_level(scene, 1.0f, level_json);
      ADD_FAILURE() << "accepted: " << level_json;
    } catch (const render::Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("sun_courtyard.json"), std::string::npos) << message;
      EXPECT_NE(message.find(needle), std::string::npos) << "'" << needle << "' not in: " << message;
    }
  };
  expect_error(R"({"decals": {"placed": []}})", "decal set file");
  expect_error(R"({"decals": {)" + set + R"(, "plaed": []}})", "unknown key 'plaed'");
  expect_error(R"({"decals": {"set": "../decals/missing.json"}})", "missing.json");
  expect_error(R"({"decals": {)" + set + R"(, "placed": [{"kind": "graffiti", "position": [0, 0, 0], "normal": [0, 1, 0]}]}})",
               "no kind 'graffiti'");
  expect_error(R"({"decals": {)" + set + R"(, "placed": [{"kind": "stain", "position": [0, 0, 0], "normal": [0, 0, 0]}]}})",
               "decals.placed[0]: normal");
  expect_error(R"({"decals": {)" + set + R"(, "placed": [{"kind": "stain", "position": [0, 0, 0], "normal": [0, 1, 0], "size": [0, 1]}]}})",
               "size");
  expect_error(R"({"decals": {)" + set + R"(, "placed": [{"kind": "stain", "position": [0, 0, 0], "normal": [0, 1, 0], "sise": 1}]}})",
               "unknown key 'sise'");
  expect_error(R"({"decals": {)" + set + R"(, "placed": [{"kind": "stain", "position": [0, 1e40, 0], "normal": [0, 1, 0]}]}})",
               "decals.placed[0]: position: 1e+40 is out of range (the limit is 1e9)");
}

TEST(Level, EmittersAndParentsLoadFromTheFileAndBadOnesNameTheEntryAndField) {
  // A pipe on a moving platform, and emitters following the pipe.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "halogen_level_emitters.json";
  std::ofstream(file) << R"({"boxes": [
      {"name": "platform", "half_extents": [1, 0.1, 1], "position": [0, 1, 0], "extras": {"path": {"points": [[0, 1, 0], [5, 1, 0]], "speed": 1}}},
      {"name": "steam_pipe", "half_extents": [0.1, 0.5, 0.1], "position": [0, 1.6, 0], "extras": {"parent": "platform"}}]})";
  const render::LoadedScene scene = render::load_scene_file(file.string());
  const Level ok = make_level(scene, 1.0f, R"({"emitters": [
      {"preset": "steam", "position": [1, 0, 2], "rate": 5, "sun_exposure": 0},
      {"position": [0, 3, 0], "velocity": [0, 2, 0], "color_start": [1, 0.5, 0.2, 1], "blend": "additive",
       "lit": false, "emitting": false, "parent": "steam_pipe"},
      {"preset": "dust", "position": [4, 1, 0], "parent": "steam_pipe"}]})");
  std::vector<const gameplay::ParticleEmitterComponent*> emitters;
  ok.registry->view<const gameplay::ParticleEmitterComponent>().each(
      [&](const gameplay::ParticleEmitterComponent& p) { emitters.push_back(&p); });
  ASSERT_EQ(emitters.size(), 3u);
  EXPECT_EQ(emitters[0]->settings.rate, 5.0f);
  EXPECT_EQ(emitters[0]->settings.lifetime, gameplay::emitter_preset("steam", "test").lifetime);
  EXPECT_EQ(emitters[1]->settings.blend, gameplay::ParticleBlend::additive);
  EXPECT_FALSE(emitters[1]->emitting);
  // The pipe follows the platform, the emitters the pipe: each keeps where the file put it.
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  const jobs::JobStatus status = jobs.run_main([&] {
    Level level = make_level(scene, 1.0f, R"({"emitters": [{"position": [0, 2.2, 0], "parent": "steam_pipe"}]})");
    ecs::Registry& r = *level.registry;
    Game game(std::move(level), jobs);
    ecs::Entity pipe = ecs::null_entity, emitter = ecs::null_entity;
    r.view<const gameplay::NameComponent>().each([&](ecs::Entity e, const gameplay::NameComponent& n) {
      if (n.name == "steam_pipe") pipe = e;
    });
    r.view<const gameplay::ParticleEmitterComponent>().each([&](ecs::Entity e, const gameplay::ParticleEmitterComponent&) { emitter = e; });
    ASSERT_FALSE(ecs::is_null(pipe));
    ASSERT_NE(r.try_get<gameplay::Parent>(pipe), nullptr);
    EXPECT_EQ(r.get<gameplay::Parent>(emitter).entity, pipe);
    const glm::dvec3 pipe_start(r.get<gameplay::WorldTransform>(pipe).world[3]);
    const glm::dvec3 emitter_start(r.get<gameplay::WorldTransform>(emitter).world[3]);
    EXPECT_NEAR(glm::distance(emitter_start, glm::dvec3(0, 2.2, 0)), 0.0, 1e-5);
    for (int t = 0; t < 60; ++t) game.tick();  // one second along the path at 1 m/s
    const glm::dvec3 pipe_moved = glm::dvec3(r.get<gameplay::WorldTransform>(pipe).world[3]) - pipe_start;
    const glm::dvec3 emitter_moved = glm::dvec3(r.get<gameplay::WorldTransform>(emitter).world[3]) - emitter_start;
    EXPECT_NEAR(pipe_moved.x, 1.0, 0.05);
    EXPECT_NEAR(glm::distance(pipe_moved, emitter_moved), 0.0, 1e-6);
  });
  ASSERT_TRUE(status.ok()) << status.message;
  auto expect_error = [&](const std::string& level_json, const std::string& needle) {
    try {
      make_level(scene, 1.0f, level_json);
      ADD_FAILURE() << "accepted: " << level_json;
    } catch (const render::Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("halogen_level_emitters.json"), std::string::npos) << message;
      EXPECT_NE(message.find(needle), std::string::npos) << "'" << needle << "' not in: " << message;
    }
  };
  expect_error(R"({"emitters": [{"position": [0, 0, 0], "lifetime": 0}]})", "emitters[0]: lifetime is 0");
  expect_error(R"({"emitters": [{}, {"position": [0, 0, 0], "max_particles": 10000000}]})", "emitters[0]: position: missing");
  expect_error(R"({"emitters": [{"position": [0, 0, 0], "velocity": [0, 1]}]})", "emitters[0]: velocity: expected 3 numbers");
  expect_error(R"({"emitters": [{"position": [0, 0, 0], "colour": [1, 1, 1, 1]}]})", "colour: not a particle emitter setting");
  expect_error(R"({"emitters": [{"preset": "fog", "position": [0, 0, 0]}]})", "no particle preset \"fog\"");
  expect_error(R"({"emitters": [{"position": [0, 0, 0], "parent": "nobody"}]})", "emitters[0]: parent: no entity is named 'nobody'");
  std::filesystem::remove(file);
}

// A frame drawn before the first tick: the held weapon is where the player holds it (its
// transform composed at start), and skinned models not yet posed are left out rather than
// drawn in bind space (the Fox's bind pose is about 100 times its size, at the origin): after
// one idle tick the same view draws the same parts plus the posed Foxes.
TEST(Game, FrameBeforeTheFirstTickShowsTheLevelAsPlaced) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f), jobs);
  render::FrameDescription before, after;
  ASSERT_TRUE(jobs.run_main([&] { game.extract(16.0f / 9.0f, before); }).ok());
  const glm::vec3 eye = glm::vec3(game.player().eye_transform()[3]);
  int weapons = 0;
  game.level().registry->view<const gameplay::WeaponViewModel, const gameplay::WorldTransform>().each(
      [&](const gameplay::WeaponViewModel&, const gameplay::WorldTransform& w) {
        ++weapons;
        EXPECT_LT(glm::length(glm::vec3(w.world[3]) - eye), 1.0f) << "the weapon is not in the player's hands";
      });
  EXPECT_EQ(weapons, 1);
  EXPECT_TRUE(before.skinned_vertices.empty());
  ASSERT_TRUE(jobs.run_main([&] {
                    game.tick(gameplay::PlayerInput{});
                    game.extract(16.0f / 9.0f, after);
                  }).ok());
  std::size_t posed = 0;
  for (const render::DrawPart& part : after.opaque) posed += part.skinned_vertex_offset >= 0 ? 1 : 0;
  EXPECT_GT(posed, 0u);
  EXPECT_EQ(before.opaque.size() + posed, after.opaque.size());
}

// Issue 25: a level script tries to destroy what the engine owns, every tick; it is refused,
// and the game goes on (the flashlight still toggles).
TEST(HostileGame, AScriptCannotDestroyThePlayerTheFlashlightOrTheWeapon) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/industrial.json"), 16.0f / 9.0f), jobs);
  const std::filesystem::path script = std::filesystem::path(testing::test_output_dir()) / "destroy_engine.lua";
  std::filesystem::create_directories(script.parent_path());
  std::ofstream(script) << R"lua(
function on_update()
  for _, name in ipairs({ "player", "flashlight", "weapon" }) do
    local ok, err = pcall(halogen.destroy, halogen.find(name))
    if ok then error("destroyed " .. name) end
    if not err:find("belongs to the engine or the level") then error(err) end
  end
end)lua";
  game.scripts().add_level_script(script.string());
  ecs::Registry& r = *game.level().registry;
  ASSERT_TRUE(jobs.run_main([&] {
                    for (int i = 0; i < 10; ++i) {
                      gameplay::PlayerInput in;
                      in.flashlight_toggle = i == 3;
                      game.tick(in);
                    }
                  }).ok());
  for (const auto& e : game.scripts().errors()) ADD_FAILURE() << e.message;
  EXPECT_TRUE(r.valid(game.player_entity()));
  EXPECT_TRUE(r.valid(game.flashlight()));
  EXPECT_TRUE(r.get<gameplay::LightComponent>(game.flashlight()).enabled);
  int weapons = 0;
  r.view<const gameplay::NameComponent>().each([&](const gameplay::NameComponent& n) { weapons += n.name == "weapon"; });
  EXPECT_EQ(weapons, 1);
}

}  // namespace
}  // namespace halogen::sandbox
