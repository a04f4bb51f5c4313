// A level from one glTF (docs/LEVELS.md "A level from one glTF"): the example level
// assets/levels/blockout.json (its geometry, lights and gameplay all in blockout.gltf, written by
// tools/make_gltf_level.py) becomes entities whose hierarchy, lights and extras are the file's;
// bad lights and extras are refused naming the file, the node and the field. ctest label `levels`.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "halogen/gameplay/components.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/player.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/error.h"
#include "halogen/render/gltf_level.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/sandbox/game.h"
#include "halogen/sandbox/level.h"

namespace halogen::sandbox {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::map<std::string, ecs::Entity> entities_by_name(const ecs::Registry& r) {
  std::map<std::string, ecs::Entity> out;
  r.view<const gameplay::NameComponent>().each([&](ecs::Entity e, const gameplay::NameComponent& n) {
    if (!out.count(n.name)) out[n.name] = e;
  });
  return out;
}

ecs::Entity parent_of(const ecs::Registry& r, ecs::Entity e) {
  const gameplay::Parent* p = r.try_get<gameplay::Parent>(e);
  return p ? p->entity : ecs::null_entity;
}

glm::dvec3 world_position(const ecs::Registry& r, ecs::Entity e) {
  return glm::dvec3(r.get<gameplay::WorldTransform>(e).world[3]);
}

TEST(GltfLevel, ExampleLevelBecomesEntitiesWithTheFilesHierarchy) {
  Level level = load_level(render::asset_path("levels/blockout.json"), 16.0f / 9.0f);
  ecs::Registry& r = *level.registry;
  gameplay::update_world_transforms(r);
  const auto named = entities_by_name(r);
  for (const char* n : {"blockout", "floor", "north wall", "platform", "deck", "crate", "lamp", "bulb", "pillar",
                        "pillar body", "pillar spot", "window", "vent", "sun", "player start"})
    ASSERT_TRUE(named.count(n)) << "no entity named '" << n << "'";
  // Every node hangs under its glTF parent, the root under nothing.
  EXPECT_TRUE(ecs::is_null(parent_of(r, named.at("blockout"))));
  for (const char* n : {"floor", "north wall", "platform", "pillar", "window", "vent", "sun", "player start"})
    EXPECT_EQ(parent_of(r, named.at(n)), named.at("blockout")) << n;
  for (const char* n : {"deck", "crate", "lamp", "bulb"}) EXPECT_EQ(parent_of(r, named.at(n)), named.at("platform")) << n;
  for (const char* n : {"pillar body", "pillar spot"}) EXPECT_EQ(parent_of(r, named.at(n)), named.at("pillar")) << n;
  // Seven mesh nodes, each a MeshRenderer on its node's entity; the empties have none.
  std::size_t meshes = 0;
  r.view<const gameplay::MeshRenderer, const gameplay::NameComponent>().each(
      [&](const gameplay::MeshRenderer&, const gameplay::NameComponent&) { ++meshes; });
  EXPECT_EQ(meshes, 7u);
  EXPECT_FALSE(r.has<gameplay::MeshRenderer>(named.at("pillar")));
  // A child keeps its glTF local placement: the crate 0.6, 0.75, 0.2 from the platform (which
  // stands on its path's first point), the spot 1.4 m up the pillar at (-2.5, 0, 0.5).
  const glm::dmat4 platform = r.get<gameplay::WorldTransform>(named.at("platform")).world;
  const glm::dvec3 crate_local = glm::dvec3(glm::inverse(platform) * r.get<gameplay::WorldTransform>(named.at("crate")).world[3]);
  EXPECT_NEAR(glm::distance(crate_local, glm::dvec3(0.6, 0.75, 0.2)), 0.0, 1e-5);
  EXPECT_NEAR(glm::distance(glm::dvec3(platform[3]), glm::dvec3(-3.0, 0.15, -3.0)), 0.0, 1e-5);
  EXPECT_NEAR(glm::distance(world_position(r, named.at("pillar spot")), glm::dvec3(-2.5, 1.4, 1.1)), 0.0, 1e-5);
  EXPECT_NEAR(glm::distance(world_position(r, named.at("floor")), glm::dvec3(0.0, -0.1, 0.0)), 0.0, 1e-6);
  // The node extras: the platform's path, the vent's emitter, the player's start.
  ASSERT_TRUE(r.has<gameplay::PathFollower>(named.at("platform")));
  EXPECT_FLOAT_EQ(r.get<gameplay::PathFollower>(named.at("platform")).speed, 0.8f);
  ASSERT_TRUE(r.has<gameplay::ParticleEmitterComponent>(named.at("vent")));
  const gameplay::ParticleEmitterComponent& vent = r.get<gameplay::ParticleEmitterComponent>(named.at("vent"));
  EXPECT_EQ(vent.settings.seed, 7u);
  EXPECT_EQ(vent.settings.rate, 30.0f);
  EXPECT_EQ(vent.settings.lifetime, gameplay::emitter_preset("steam", "test").lifetime);
  EXPECT_TRUE(level.player.enabled);
  EXPECT_NEAR(glm::distance(level.player.position, glm::vec3(0.0f, 0.0f, 5.0f)), 0.0f, 1e-6f);
  EXPECT_NEAR(level.player.yaw, 0.0f, 1e-6f);
}

TEST(GltfLevel, KhrLightsBecomeEngineLightsInTheirUnits) {
  Level level = load_level(render::asset_path("levels/blockout.json"), 16.0f / 9.0f);
  ecs::Registry& r = *level.registry;
  gameplay::update_world_transforms(r);
  const auto named = entities_by_name(r);
  // The point light: 250 cd at 100 lux per unit is 2.5; its glTF range is its radius.
  const gameplay::LightComponent& lamp = r.get<gameplay::LightComponent>(named.at("lamp"));
  EXPECT_EQ(lamp.light.type, render::LocalLightType::point);
  EXPECT_FLOAT_EQ(lamp.light.intensity, 2.5f);
  EXPECT_FLOAT_EQ(lamp.light.radius, 7.0f);
  EXPECT_EQ(lamp.light.color, glm::vec3(1.0f, 0.78f, 0.5f));
  EXPECT_FALSE(lamp.light.cast_shadows);
  // The spot: 400 cd, no range (ends where 400 / d^2 is 1 lux: 20 m), glTF's cone half-angles,
  // shining down the node's -Z (turned to point down), shadowed by its extras.
  const gameplay::LightComponent& spot = r.get<gameplay::LightComponent>(named.at("pillar spot"));
  EXPECT_EQ(spot.light.type, render::LocalLightType::spot);
  EXPECT_FLOAT_EQ(spot.light.intensity, 4.0f);
  EXPECT_NEAR(spot.light.radius, 20.0f, 1e-4f);
  EXPECT_FLOAT_EQ(spot.light.outer_angle, 0.6f);
  EXPECT_FLOAT_EQ(spot.light.inner_angle, 0.35f);
  EXPECT_TRUE(spot.light.cast_shadows);
  const glm::dmat4 spot_world = r.get<gameplay::WorldTransform>(named.at("pillar spot")).world;
  EXPECT_NEAR(glm::distance(-glm::normalize(glm::dvec3(spot_world[2])), glm::dvec3(0, -1, 0)), 0.0, 1e-5);
  // The directional light: 90 lux is 0.9, a sun travelling down its node's -Z.
  std::vector<gameplay::SunComponent> suns;
  r.view<const gameplay::SunComponent>().each([&](const gameplay::SunComponent& s) { suns.push_back(s); });
  ASSERT_EQ(suns.size(), 1u);
  EXPECT_FLOAT_EQ(suns[0].sun.intensity, 0.9f);
  EXPECT_TRUE(suns[0].sun.cast_shadows);
  const glm::vec3 expected = glm::quat(glm::vec3(0.0f, glm::radians(-35.0f), 0.0f)) *
                             (glm::quat(glm::vec3(glm::radians(-50.0f), 0.0f, 0.0f)) * glm::vec3(0, 0, -1));
  EXPECT_NEAR(glm::distance(suns[0].sun.direction, expected), 0.0f, 1e-5f);
  EXPECT_LT(suns[0].sun.direction.y, -0.5f);  // from above
  std::size_t locals = 0;
  r.view<const gameplay::LightComponent>().each([&](const gameplay::LightComponent&) { ++locals; });
  EXPECT_EQ(locals, 2u);
}

TEST(GltfLevel, WhatHangsOnTheMovingPlatformMovesWithIt) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/blockout.json"), 16.0f / 9.0f), jobs);
  ecs::Registry& r = *game.level().registry;
  const auto named = entities_by_name(r);
  const ecs::Entity platform = named.at("platform"), crate = named.at("crate"), lamp = named.at("lamp");
  const glm::dvec3 platform_start = world_position(r, platform);
  ASSERT_TRUE(jobs.run_main([&] {
                    for (int t = 0; t < 120; ++t) game.tick();  // two seconds at 0.8 m/s
                  }).ok());
  const glm::dmat4 p = r.get<gameplay::WorldTransform>(platform).world;
  EXPECT_NEAR(glm::distance(glm::dvec3(p[3]), platform_start), 1.6, 0.05);
  for (auto [e, local] : {std::pair{crate, glm::dvec3(0.6, 0.75, 0.2)}, std::pair{lamp, glm::dvec3(-0.8, 1.6, 0.0)}})
    EXPECT_NEAR(glm::distance(glm::dvec3(glm::inverse(p) * r.get<gameplay::WorldTransform>(e).world[3]), local), 0.0, 1e-5);
  EXPECT_TRUE(game.scripts().errors().empty());
}

// Nodes marked "probe" are the level's probe positions (the bake's and the ProbeComponents'),
// and a node's "decal" is a decal at the node facing down its -Z; the deck's stain rides the
// moving platform, its projection box following the deck in the frame's decal list.
TEST(GltfLevel, ProbeAndDecalNodesPlaceProbesAndDecalsThatFollowTheirParents) {
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(render::asset_path("levels/blockout.json"), 16.0f / 9.0f), jobs);
  ecs::Registry& r = *game.level().registry;
  std::vector<glm::dvec3> probes;
  r.view<const gameplay::ProbeComponent>().each([&](const gameplay::ProbeComponent& p) { probes.push_back(p.position); });
  ASSERT_EQ(probes.size(), 9u);
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(glm::distance(probes[i], glm::dvec3(-4.5 + 4.5 * (i % 3), 1.5, -4.5 + 4.5 * (i / 3))), 0.0, 1e-6) << i;
  EXPECT_EQ(game.level().probe_bake.state, "baked") << game.level().probe_bake.message;
  const auto named = entities_by_name(r);
  const render::DecalSet& set = game.level().decals;
  ASSERT_TRUE(r.has<gameplay::DecalComponent>(named.at("poster")));
  const gameplay::DecalComponent& poster = r.get<gameplay::DecalComponent>(named.at("poster"));
  EXPECT_EQ(int(poster.material), set.find("poster"));
  EXPECT_EQ(poster.size, glm::vec2(1.2f, 1.6f));
  EXPECT_FLOAT_EQ(poster.depth, 0.3f);
  ASSERT_TRUE(r.has<gameplay::DecalComponent>(named.at("deck stain")));
  EXPECT_EQ(int(r.get<gameplay::DecalComponent>(named.at("deck stain")).material), set.find("stain"));
  EXPECT_EQ(parent_of(r, named.at("deck stain")), named.at("platform"));

  // The frame's decal boxes: the stain's centre on the deck, its normal up, wherever the deck is.
  auto stain_box = [&](glm::dvec3* deck_at) {  // and where the node is, in the frame's space
    render::FrameDescription frame;
    EXPECT_TRUE(jobs.run_main([&] { game.extract_tick(16.0f / 9.0f, frame, 720.0f); }).ok());
    *deck_at = glm::dvec3(r.get<gameplay::WorldTransform>(named.at("platform")).world * glm::dvec4(0.8, 0.15, -0.3, 1.0)) -
               frame.origin;
    for (const render::Decal& d : frame.decals)
      if (int(d.material) == set.find("stain")) return d.box;
    ADD_FAILURE() << "no stain in the frame's decals";
    return glm::mat4(1.0f);
  };
  for (int round = 0; round < 2; ++round) {
    glm::dvec3 stain;  // where the deck carries the stain's node
    const glm::mat4 box = stain_box(&stain);
    EXPECT_NEAR(glm::distance(glm::dvec3(box[3]), stain), 0.0, 1e-4) << round;
    EXPECT_NEAR(glm::distance(glm::normalize(glm::vec3(box[2])), glm::vec3(0, 1, 0)), 0.0f, 1e-5f) << round;
    ASSERT_TRUE(jobs.run_main([&] {
                      for (int t = 0; t < 90; ++t) game.tick();
                    }).ok());
  }
  EXPECT_GT(glm::distance(world_position(r, named.at("platform")), glm::dvec3(-3.0, 0.15, -3.0)), 1.0);
}

// The light conversions alone, against glTF's units.
TEST(GltfLevel, LightUnitsFollowTheDocumentedConversion) {
  render::LightAsset point;
  point.type = render::LightType::point;
  point.intensity = 900.0f;  // cd
  point.world = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
  render::GltfLightUnits units;
  units.lux_per_unit = 300.0f;
  units.cutoff_lux = 4.0f;
  std::vector<std::string> warnings;
  const render::LocalLight l = render::local_light_from_gltf(point, units, warnings);
  EXPECT_FLOAT_EQ(l.intensity, 3.0f);
  EXPECT_FLOAT_EQ(l.radius, 15.0f);  // sqrt(900 / 4)
  EXPECT_EQ(l.position, glm::vec3(1, 2, 3));
  render::LightAsset wide;
  wide.type = render::LightType::spot;
  wide.outer_cone = 1.5707963f;  // glTF allows pi/2; the engine's cone stops at 89 degrees
  wide.inner_cone = 1.5f;
  wide.range = 3.0f;
  const render::LocalLight s = render::local_light_from_gltf(wide, units, warnings);
  EXPECT_FLOAT_EQ(s.outer_angle, glm::radians(89.0f));
  EXPECT_LE(s.inner_angle, s.outer_angle);
  EXPECT_FLOAT_EQ(s.radius, 3.0f);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("outerConeAngle"), std::string::npos);
}

// A copy of the example level in a folder of its own, its glTF changed by `edit`.
struct EditedLevel {
  fs::path dir;
  explicit EditedLevel(const std::string& name, const std::function<void(json&)>& edit) {
    dir = fs::temp_directory_path() / ("halogen_gltf_level_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(render::asset_path("levels/blockout.bin"), dir / "blockout.bin");
    std::ifstream in(render::asset_path("levels/blockout.gltf"));
    json doc = json::parse(in);
    edit(doc);
    std::ofstream(dir / "blockout.gltf") << doc.dump(1);
    std::ofstream(dir / "level.json") << level_file(json::object());
  }
  // The wrapping level file: the glTF, the decal set its decal nodes name, and `more`.
  static std::string level_file(json more) {
    more["gltf_level"] = "blockout.gltf";
    more["decals"] = {{"set", render::asset_path("decals/decals.json")}};
    return more.dump();
  }
  ~EditedLevel() { fs::remove_all(dir); }
  std::string level() const { return (dir / "level.json").string(); }
};

json& node_named(json& doc, const std::string& name) {
  for (json& n : doc["nodes"])
    if (n.value("name", "") == name) return n;
  throw std::runtime_error("no node " + name);
}

void expect_refused(const std::string& name, const std::function<void(json&)>& edit, std::vector<std::string> needles) {
  const EditedLevel level(name, edit);
  try {
    load_level(level.level(), 1.0f);
    ADD_FAILURE() << name << ": accepted";
  } catch (const render::Error& e) {
    const std::string message = e.what();
    needles.push_back("blockout.gltf");
    for (const std::string& needle : needles)
      EXPECT_NE(message.find(needle), std::string::npos) << name << ": '" << needle << "' not in: " << message;
  }
}

TEST(GltfLevel, TheGltfsCameraFramesALevelFileWithoutOne) {
  const EditedLevel level("camera", [](json& d) {
    d["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"znear", 0.2}, {"zfar", 300.0}}}}});
    d["nodes"].push_back({{"name", "view"}, {"camera", 0}, {"translation", {1.0, 2.0, 3.0}}});
    d["scenes"][0]["nodes"].push_back(d["nodes"].size() - 1);
  });
  const render::LoadedScene scene = render::load_scene_file(level.level());
  EXPECT_EQ(scene.camera.position, glm::vec3(1.0f, 2.0f, 3.0f));
  EXPECT_EQ(scene.camera.target, glm::vec3(1.0f, 2.0f, 2.0f));  // down the node's -Z
  EXPECT_FLOAT_EQ(scene.camera.yfov, 0.9f);
  EXPECT_FLOAT_EQ(scene.camera.zfar, 300.0f);
  EXPECT_EQ(scene.gltf_level, (level.dir / "blockout.gltf").lexically_normal().string());
}

TEST(GltfLevel, TheScenesOwnExtrasCarryTheSeedAndTheLevelScripts) {
  const EditedLevel edited("scene_extras", [](json& d) {
    d["scenes"][0]["extras"] = {{"seed", 4242}, {"scripts", {"scripts/a.lua", "scripts/b.lua"}}};
  });
  const Level level = load_level(edited.level(), 1.0f);
  EXPECT_EQ(level.seed, 4242u);
  std::vector<std::string> scripts;
  for (const ScriptAttachment& s : level.scripts)
    if (ecs::is_null(s.entity)) scripts.push_back(s.path);
  EXPECT_EQ(scripts, (std::vector<std::string>{"scripts/a.lua", "scripts/b.lua"}));
}

TEST(GltfLevel, ThePlayerStartsLookingWhereItsNodeLooksPitchIncluded) {
  // Turned 90 degrees left, then tilted 20 degrees down: glTF's rotation is [x, y, z, w].
  const glm::quat q = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0)) *
                      glm::angleAxis(glm::radians(-20.0f), glm::vec3(1, 0, 0));
  const EditedLevel edited("player_pitch", [&](json& d) { node_named(d, "player start")["rotation"] = {q.x, q.y, q.z, q.w}; });
  const Level level = load_level(edited.level(), 1.0f);
  ASSERT_TRUE(level.player.enabled);
  EXPECT_NEAR(glm::degrees(level.player.yaw), 90.0f, 1e-3f);
  EXPECT_NEAR(glm::degrees(level.player.pitch), -20.0f, 1e-3f);
  // The game spawns the player so: their view looks down the node's -Z.
  jobs::JobScheduler jobs(jobs::SchedulerConfig{});
  Game game(load_level(edited.level(), 1.0f), jobs);
  const gameplay::PlayerState& st = game.player().state();
  const glm::vec3 look = gameplay::view_direction(st.yaw, st.pitch);
  EXPECT_NEAR(glm::distance(look, q * glm::vec3(0, 0, -1)), 0.0f, 1e-4f);
}

TEST(GltfLevel, BadSceneExtrasNameTheFileTheSceneAndTheField) {
  expect_refused("scene_unknown", [](json& d) { d["scenes"][0]["extras"] = {{"gravity", 9.8}}; },
                 {"scene", "extras: unknown key 'gravity'", "seed, scripts"});
  expect_refused("scene_seed", [](json& d) { d["scenes"][0]["extras"] = {{"seed", -1}}; },
                 {"scene", "extras.seed: expected a whole number >= 0"});
  expect_refused("scene_scripts", [](json& d) { d["scenes"][0]["extras"] = {{"scripts", {"a.lua", 3}}}; },
                 {"scene", "extras.scripts[1]: expected a path"});
  // A key in both the level file and the scene: which one was meant is not guessed.
  const EditedLevel both("scene_and_file", [](json& d) { d["scenes"][0]["extras"] = {{"seed", 1}}; });
  std::ofstream(both.dir / "level.json") << EditedLevel::level_file({{"seed", 2}});
  try {
    load_level(both.level(), 1.0f);
    ADD_FAILURE() << "a seed in both places was accepted";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("extras.seed: also given by the level file"), std::string::npos) << e.what();
  }
}

TEST(GltfLevel, BadLightsAndExtrasNameTheFileTheNodeAndTheField) {
  expect_refused("wide_spot", [](json& d) { d["extensions"]["KHR_lights_punctual"]["lights"][1]["spot"]["outerConeAngle"] = 2.0; },
                 {"/extensions/KHR_lights_punctual/lights/1/spot/outerConeAngle", "(0, pi/2]", "'pillar spot'"});
  expect_refused("string_intensity",
                 [](json& d) { d["extensions"]["KHR_lights_punctual"]["lights"][0]["intensity"] = "bright"; },
                 {"/extensions/KHR_lights_punctual/lights/0/intensity", "must be a number", "node", "'lamp'"});
  expect_refused("inner_past_outer",
                 [](json& d) { d["extensions"]["KHR_lights_punctual"]["lights"][1]["spot"]["innerConeAngle"] = 0.7; },
                 {"spot/innerConeAngle", "less than outerConeAngle", "'pillar spot'"});
  expect_refused("unknown_type", [](json& d) { d["extensions"]["KHR_lights_punctual"]["lights"][0]["type"] = "area"; },
                 {"lights/0/type", "\"area\"", "'lamp'"});
  expect_refused("missing_light",
                 [](json& d) { node_named(d, "lamp")["extensions"]["KHR_lights_punctual"]["light"] = 9; },
                 {"/extensions/KHR_lights_punctual/light", "light 9 does not exist", "'lamp'"});
  expect_refused("unknown_extra", [](json& d) { node_named(d, "crate")["extras"] = {{"colour", "red"}}; },
                 {"node", "'crate'", "extras: unknown key 'colour'"});
  expect_refused("wrong_type_extra", [](json& d) { node_named(d, "player start")["extras"]["player_start"] = "yes"; },
                 {"'player start'", "extras.player_start: expected true or false"});
  expect_refused("bad_emitter", [](json& d) { node_named(d, "vent")["extras"]["emitter"]["lifetime"] = 0; },
                 {"'vent'", "extras.emitter", "lifetime"});
  expect_refused("emitter_position", [](json& d) { node_named(d, "vent")["extras"]["emitter"]["position"] = {0, 0, 0}; },
                 {"'vent'", "extras.emitter.position"});
  expect_refused("shadow_flag", [](json& d) { node_named(d, "pillar spot")["extras"]["cast_shadows"] = 1; },
                 {"'pillar spot'", "extras.cast_shadows: expected true or false"});
  expect_refused("script_type", [](json& d) { node_named(d, "crate")["extras"] = {{"script", 3}}; },
                 {"'crate'", "extras.script: expected a string"});
  expect_refused("parent_extra", [](json& d) { node_named(d, "crate")["extras"] = {{"parent", "deck"}}; },
                 {"'crate'", "unknown key 'parent'"});
  expect_refused("probe_flag", [](json& d) { node_named(d, "probe 4")["extras"]["probe"] = "yes"; },
                 {"'probe 4'", "extras.probe: expected true or false"});
  expect_refused("decal_kind", [](json& d) { node_named(d, "poster")["extras"]["decal"]["kind"] = "graffiti"; },
                 {"'poster'", "extras.decal.kind: the set has no kind 'graffiti'"});
  expect_refused("decal_size", [](json& d) { node_named(d, "poster")["extras"]["decal"]["size"] = {0, 1}; },
                 {"'poster'", "extras.decal.size: expected [width, height]"});
  expect_refused("decal_key", [](json& d) { node_named(d, "poster")["extras"]["decal"]["normal"] = {0, 0, 1}; },
                 {"'poster'", "extras.decal", "unknown key 'normal'"});
  // A decal node in a level without a decal set.
  const EditedLevel no_set("decal_no_set", [](json&) {});
  std::ofstream(no_set.dir / "level.json") << R"({"gltf_level": "blockout.gltf"})";
  try {
    load_level(no_set.level(), 1.0f);
    ADD_FAILURE() << "a decal node without a decal set was accepted";
  } catch (const render::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'deck stain': extras.decal.kind: the level has no decal set"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace halogen::sandbox
