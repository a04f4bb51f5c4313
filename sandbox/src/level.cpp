// See level.h.
#include "halogen/sandbox/level.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <sstream>
#include <string_view>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "halogen/bake/baked_level.h"
#include "halogen/bake/error.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/log.h"
#include "halogen/render/procedural.h"
#include "halogen/render/vk_check.h"
#include "halogen/scripts/script_component.h"

namespace halogen::sandbox {
namespace {

using nlohmann::json;

// A spot shines along its transform's -Z.
glm::mat4 light_matrix(const render::LocalLight& light) {
  const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
  const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::translate(glm::mat4(1.0f), light.position) * glm::inverse(glm::lookAt(glm::vec3(0.0f), dir, up));
}

struct ExtrasReader {
  std::string file;
  std::string where;
  [[noreturn]] void fail(const std::string& what) const {
    throw render::Error("level '" + file + "': " + where + ": " + what);
  }
  glm::vec3 vec3(const json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
      fail(key + ": expected an array of 3 numbers");
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(j[i].get<double>()) <= gameplay::kMaxWorldCoordinate)) {
        char v[32];
        std::snprintf(v, sizeof v, "%g", j[i].get<double>());
        fail(key + ": " + v + " is out of range (the limit is 1e9)");
      }
    return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
  }
  gameplay::PathFollower path(const json& p) const {
    if (!p.is_object()) fail("extras.path: expected an object with points and speed");
    gameplay::PathFollower f;
    const json points = p.value("points", json());
    if (!points.is_array() || points.size() < 2) fail("extras.path.points: expected at least 2 points");
    for (std::size_t i = 0; i < points.size(); ++i) f.points.push_back(vec3(points[i], "extras.path.points"));
    const json speed = p.value("speed", json(1.0));
    if (!speed.is_number() || !(speed.get<float>() >= 0.0f) || speed.get<float>() > 1000.0f)
      fail("extras.path.speed: expected a number in [0, 1000]");
    f.speed = speed.get<float>();
    const json loop = p.value("loop", json(true));
    if (!loop.is_boolean()) fail("extras.path.loop: expected true or false");
    f.loop = loop.get<bool>();
    return f;
  }
  // Fails on a key of `object` not in `allowed`, naming it and the allowed ones.
  void only_keys(const json& object, std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : object.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string names;
      for (std::string_view a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
      fail("unknown key '" + key + "' (" + names + ")");
    }
  }
  std::string string(const json& extras, const char* key) const {
    if (!extras.contains(key)) return "";
    if (!extras[key].is_string()) fail(std::string("extras.") + key + ": expected a string");
    return extras[key].get<std::string>();
  }
};

// "emitters": [{"preset"?, "position", "emitting"?, <any particle setting>...}]: a particle
// emitter entity each (docs/LEVELS.md), its settings the preset's (or the defaults) with the
// entry's fields over them, validated whole.
// An entry's "parent": the name of the entity it follows (docs/LEVELS.md).
// A glTF level's node names its parent exactly (`parent_entity`), not by name, and keeps its
// placement relative to it as the file gives it (`local`), wherever a path has moved the parent.
struct PendingParent {
  ecs::Entity child;
  std::string parent;
  std::string where;
  ecs::Entity parent_entity = ecs::null_entity;
  glm::dmat4 local{1.0};
};

// The world placement `e` has now: its Transform under its parents' (the file places every
// entry in the world).
glm::dmat4 world_now(const ecs::Registry& r, ecs::Entity e) {
  glm::dmat4 m = gameplay::to_matrix(r.get<gameplay::Transform>(e));
  for (const gameplay::Parent* p = r.try_get<gameplay::Parent>(e); p != nullptr; p = r.try_get<gameplay::Parent>(p->entity))
    m = gameplay::to_matrix(r.get<gameplay::Transform>(p->entity)) * m;
  return m;
}

// Links each child to the first entity of its parent's name, keeping where the file put it: its
// Transform becomes relative to the parent's placement. A missing name or a loop is an error
// naming the entry.
void link_parents(Level& level, const std::vector<PendingParent>& pending, const std::string& file) {
  ecs::Registry& r = *level.registry;
  for (const PendingParent& p : pending) {
    const ExtrasReader reader{file, p.where};
    ecs::Entity parent = p.parent_entity;
    if (ecs::is_null(parent))
      r.view<const gameplay::NameComponent>().each([&](ecs::Entity e, const gameplay::NameComponent& n) {
        if (ecs::is_null(parent) && n.name == p.parent && r.has<gameplay::Transform>(e)) parent = e;
      });
    if (ecs::is_null(parent)) reader.fail("parent: no entity is named '" + p.parent + "'");
    if (gameplay::would_cycle(r, p.child, parent)) reader.fail("parent: '" + p.parent + "' would make a loop");
    const glm::dmat4 world = world_now(r, p.child);
    r.emplace<gameplay::Parent>(p.child, gameplay::Parent{parent});
    if (gameplay::PathFollower* f = r.try_write<gameplay::PathFollower>(p.child); f && !ecs::is_null(p.parent_entity))
      f->local = glm::mat4(p.local);  // a path under a parent runs in the parent's space
    else
      r.write<gameplay::Transform>(p.child) = gameplay::transform_from(
          ecs::is_null(p.parent_entity) ? glm::inverse(world_now(r, parent)) * world : p.local);
  }
}

// One emitter entry's settings (the preset's, then its fields) and "emitting", validated whole;
// "position" and "parent" are the caller's. `where` names the entry in messages.
gameplay::ParticleEmitterComponent read_emitter(const json& entry, const std::string& file, const std::string& where) {
  const ExtrasReader er{file, where};
  if (!entry.is_object()) er.fail("expected an object");
  gameplay::ParticleEmitterComponent emitter;
  try {
    if (entry.contains("preset")) {
      if (!entry["preset"].is_string()) er.fail("preset: expected a name");
      emitter.settings = gameplay::emitter_preset(entry["preset"].get<std::string>(), where + ": preset");
    }
    for (const auto& [key, value] : entry.items()) {
      if (key == "preset" || key == "position" || key == "emitting" || key == "parent") continue;
      std::vector<double> numbers;
      std::string text;
      if (value.is_number()) {
        numbers.push_back(value.get<double>());
      } else if (value.is_array()) {
        for (const json& v : value) {
          if (!v.is_number()) er.fail(key + ": expected numbers");
          numbers.push_back(v.get<double>());
        }
      } else if (value.is_string()) {
        text = value.get<std::string>();
      } else if (value.is_boolean()) {
        text = value.get<bool>() ? "true" : "false";
      } else {
        er.fail(key + ": expected a number, an array of numbers, a name or true/false");
      }
      if (gameplay::emitter_field_is_text(key) != numbers.empty())
        er.fail(key + (numbers.empty() ? ": expected a number or numbers" : ": expected a name or true/false"));
      gameplay::set_emitter_field(emitter.settings, key, numbers, text, where);
    }
    gameplay::validate_emitter(emitter.settings, where);
  } catch (const std::invalid_argument& e) {  // it names the entry and the field
    throw render::Error("level '" + file + "': " + e.what());
  }
  const json emitting = entry.value("emitting", json(true));
  if (!emitting.is_boolean()) er.fail("emitting: expected true or false");
  emitter.emitting = emitting.get<bool>();
  return emitter;
}

void add_emitters(Level& level, const json& list, const std::string& file, std::vector<PendingParent>& parents) {
  if (!list.is_array()) ExtrasReader{file, "emitters"}.fail("expected an array of emitters");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "emitters[" + std::to_string(i) + "]";
    const ExtrasReader er{file, where};
    const json& entry = list[i];
    gameplay::ParticleEmitterComponent emitter = read_emitter(entry, file, where);
    if (!entry.contains("position")) er.fail("position: missing");
    const glm::vec3 position = er.vec3(entry["position"], "position");
    ecs::Registry& r = *level.registry;
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, gameplay::Transform{glm::dvec3(position)});
    gameplay::WorldTransform w;
    w.world = w.prev_world = glm::translate(glm::dmat4(1.0), glm::dvec3(position));
    r.emplace<gameplay::WorldTransform>(e, w);
    r.emplace<gameplay::ParticleEmitterComponent>(e, std::move(emitter));
    if (entry.contains("parent")) {
      if (!entry["parent"].is_string()) er.fail("parent: expected a name");
      parents.push_back({e, entry["parent"].get<std::string>(), where});
    }
  }
}

// A glTF level's default scene's own extras (docs/LEVELS.md "A level from one glTF"): the
// level-wide keys a content tool can carry there instead of the wrapping level file, "seed"
// and "scripts" (level scripts, paths relative to the level file). A key given in both places
// is an error (which one was meant is not for the loader to guess), as is any other key.
void apply_scene_extras(Level& level, const render::LoadedScene& scene, const json& level_doc) {
  if (scene.gltf_level_extras.empty()) return;
  const ExtrasReader reader{scene.source, "glTF '" + scene.gltf_level + "' scene"};
  json extras;
  try {
    extras = json::parse(scene.gltf_level_extras);
  } catch (const json::exception& e) {
    reader.fail(std::string("extras: ") + e.what());
  }
  if (!extras.is_object()) reader.fail("extras: expected an object");
  ExtrasReader{reader.file, reader.where + ": extras"}.only_keys(extras, {"seed", "scripts"});
  for (const auto& [key, value] : extras.items())
    if (level_doc.is_object() && level_doc.contains(key))
      reader.fail("extras." + key + ": also given by the level file; give it in one place");
  if (extras.contains("seed")) {
    if (!extras["seed"].is_number_unsigned()) reader.fail("extras.seed: expected a whole number >= 0");
    level.seed = extras["seed"].get<uint64_t>();
  }
  if (extras.contains("scripts")) {
    const json& s = extras["scripts"];
    if (!s.is_array()) reader.fail("extras.scripts: expected an array of paths");
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s[i].is_string()) reader.fail("extras.scripts[" + std::to_string(i) + "]: expected a path");
      level.scripts.push_back({ecs::null_entity, s[i].get<std::string>(), {}});
    }
  }
}

// A decal's "size" ([width, height], default 0.5 m each) and "depth" (default 0.2 m) from `p`
// (the file's decals.placed[i], a node's extras.decal; `prefix` names the field in errors).
void read_decal_shape(const ExtrasReader& reader, const json& p, const std::string& prefix, gameplay::DecalComponent& decal) {
  const json size = p.value("size", json::array({0.5, 0.5}));
  if (!size.is_array() || size.size() != 2 || !size[0].is_number() || !size[1].is_number() ||
      !(size[0].get<float>() > 0.0f && size[0].get<float>() <= 100.0f) ||
      !(size[1].get<float>() > 0.0f && size[1].get<float>() <= 100.0f))
    reader.fail(prefix + "size: expected [width, height] in metres, each in (0, 100]");
  decal.size = {size[0].get<float>(), size[1].get<float>()};
  const json depth = p.value("depth", json(0.2));
  if (!depth.is_number() || !(depth.get<float>() > 0.0f && depth.get<float>() <= 100.0f))
    reader.fail(prefix + "depth: expected metres in (0, 100]");
  decal.depth = depth.get<float>();
}

// The kind `p["kind"]` names in the level's decal set (loaded from the file's "decals").
uint32_t decal_kind(const Level& level, const ExtrasReader& reader, const json& p, const std::string& prefix) {
  if (!p.contains("kind") || !p["kind"].is_string()) reader.fail(prefix + "kind: expected the name of a kind of the set");
  if (level.decals.kinds.empty())
    reader.fail(prefix + "kind: the level has no decal set (the level file's \"decals\": {\"set\": path})");
  const int kind = level.decals.find(p["kind"].get<std::string>());
  if (kind < 0) reader.fail(prefix + "kind: the set has no kind '" + p["kind"].get<std::string>() + "'");
  return static_cast<uint32_t>(kind);
}

// A glTF node's extras "decal" ({"kind", "size", "depth"}): a decal at the node, facing down its
// -Z (the DecalComponent's normal is the node's +Z, in its own frame: the extraction turns it
// with the node's world transform, so a decal under a moving parent moves with it). Its kind is
// looked up once the level file's decal set is loaded.
struct NodeDecal {
  ecs::Entity entity;
  json entry;
  ExtrasReader reader;
};

std::string kind_name(render::SceneObject::Kind k) {
  return k == render::SceneObject::Kind::model ? "model"
         : k == render::SceneObject::Kind::box ? "box"
         : k == render::SceneObject::Kind::light ? "light"
                                                 : "node";
}

// A glTF level node's extras (docs/LEVELS.md "A level from one glTF"): the keys a level file's
// entry takes (read by make_level), plus what only a node says: "emitter" (an emitter entry
// without position or parent: the node places it), "player_start" (the player starts at the
// node, looking down its -Z), "cast_shadows" (a light's, read by render::append_gltf_level).
// A content tool exports every custom property, so any other key is an error, not ignored.
void apply_node_extras(Level& level, const ExtrasReader& reader, const json& extras, ecs::Entity e,
                       const glm::mat4& world, std::vector<NodeDecal>& decals) {
  ExtrasReader{reader.file, reader.where + ": extras"}.only_keys(
      extras, {"path", "script", "params", "animation", "destroyable", "emitter", "player_start", "cast_shadows", "probe",
               "decal"});
  // "probe": true marks a probe position (read by the bake and by add_baked_light through
  // bake::listed_probe_positions, which checks it the same way).
  if (extras.contains("probe") && !extras["probe"].is_boolean()) reader.fail("extras.probe: expected true or false");
  if (extras.contains("decal")) {
    const json& entry = extras["decal"];
    if (!entry.is_object()) reader.fail("extras.decal: expected an object with kind, size, depth");
    ExtrasReader{reader.file, reader.where + ": extras.decal"}.only_keys(entry, {"kind", "size", "depth"});
    decals.push_back({e, entry, reader});
  }
  if (extras.contains("emitter")) {
    const json& entry = extras["emitter"];
    for (const char* key : {"position", "parent"})
      if (entry.is_object() && entry.contains(key))
        reader.fail(std::string("extras.emitter.") + key + ": not for a node's emitter (the node places it)");
    level.registry->emplace<gameplay::ParticleEmitterComponent>(e, read_emitter(entry, reader.file, reader.where + ": extras.emitter"));
  }
  if (extras.contains("player_start")) {
    if (!extras["player_start"].is_boolean()) reader.fail("extras.player_start: expected true or false");
    if (extras["player_start"].get<bool>()) {
      if (level.player.enabled) reader.fail("extras.player_start: a second node marks the player's start");
      const glm::vec3 forward = -glm::vec3(world[2]);
      if (!(glm::length(forward) > 1e-6f)) reader.fail("extras.player_start: the node is scaled to nothing (no direction to look in)");
      level.player.enabled = true;
      level.player.position = reader.vec3(json::array({world[3].x, world[3].y, world[3].z}), "position");
      level.player.yaw = std::atan2(-forward.x, -forward.z);  // 0 looks down -Z, > 0 turned left
      level.player.pitch = std::asin(std::clamp(glm::normalize(forward).y, -1.0f, 1.0f));  // > 0 looks up
    }
  }
}

// The lightmapped instances: one binding list per instance whose every primitive has a lightmap
// part with per-vertex UVs (the renderer draws those lightmapped); its MeshRenderer names it.
// Other instances (a model without TEXCOORD_1, a part whose charts split a vertex) take the IBL.
void bind_lightmaps(Level& level) {
  const render::SceneAsset& asset = level.asset;
  std::vector<uint32_t> first_primitive(asset.meshes.size() + 1, 0);  // the GpuScene's numbering
  for (std::size_t m = 0; m < asset.meshes.size(); ++m)
    first_primitive[m + 1] = first_primitive[m] + static_cast<uint32_t>(asset.meshes[m].primitives.size());
  std::vector<std::vector<gameplay::LightmapBinding>> per_instance(asset.instances.size());
  for (std::size_t p = 0; p < level.lightmaps.parts.size(); ++p) {
    const render::LightmapPart& part = level.lightmaps.parts[p];
    if (part.instance >= asset.instances.size() || part.vertex_uv.empty()) continue;
    const uint32_t mesh = asset.instances[part.instance].mesh;
    if (part.primitive >= asset.meshes[mesh].primitives.size()) continue;
    per_instance[part.instance].push_back({first_primitive[mesh] + part.primitive, static_cast<int32_t>(p)});
  }
  level.lightmap_bindings.clear();
  for (std::size_t i = 0; i < per_instance.size() && i < level.instance_entities.size(); ++i) {
    const uint32_t mesh = asset.instances[i].mesh;
    if (per_instance[i].empty() || per_instance[i].size() != asset.meshes[mesh].primitives.size()) continue;
    const ecs::Entity e = level.instance_entities[i];
    if (!level.registry->valid(e) || !level.registry->try_get<gameplay::MeshRenderer>(e)) continue;
    level.registry->write<gameplay::MeshRenderer>(e).lightmaps = static_cast<int32_t>(level.lightmap_bindings.size());
    level.lightmap_bindings.push_back(std::move(per_instance[i]));
  }
}

// The level's probes as ProbeComponent entities (created last: every other entity keeps its
// number) and its lightmaps; a bake that is missing, stale or corrupt is a warning naming the
// file, and the probes stay unbaked (zero coefficients: the ambient stands in).
void add_baked_light(Level& level, const render::LoadedScene& scene, const std::string& level_json) {
  bake::LevelProbes probes;
  try {
    probes = bake::load_level_probes(scene, level_json);
  } catch (const bake::Error& e) {
    throw render::Error(std::string("level ") + e.what());  // a malformed "probes" or "probe_radius"
  }
  level.probe_bake = {probes.file, bake::bake_state_name(probes.state), probes.message};
  if (!probes.message.empty()) HALOGEN_LOG_WARN("level '%s': probes: %s", scene.source.c_str(), probes.message.c_str());
  for (std::size_t i = 0; i < probes.positions.size(); ++i) {
    gameplay::ProbeComponent p;
    p.position = glm::dvec3(probes.positions[i]);
    p.radius = probes.radius;
    p.baked = !probes.sh.empty();
    if (p.baked) p.sh = probes.sh[i].c;
    level.registry->emplace<gameplay::ProbeComponent>(level.registry->create(), p);
  }
  bake::LevelLightmaps maps = bake::load_level_lightmaps(scene);
  level.lightmap_bake = {maps.file, bake::bake_state_name(maps.state), maps.message};
  if (!maps.message.empty()) HALOGEN_LOG_WARN("level '%s': lightmaps: %s", scene.source.c_str(), maps.message.c_str());
  level.lightmaps = std::move(maps.set);
  bind_lightmaps(level);
}

// An entry's extras keys that a level file's entries and a glTF level's nodes share (docs/LEVELS.md):
// "path", "script" and "params", "animation", "destroyable", "parent", for each of its entities.
void apply_entry_extras(Level& level, const ExtrasReader& reader, const json& extras,
                        const std::vector<std::pair<ecs::Entity, glm::mat4>>& entities, std::vector<PendingParent>& parents) {
  ecs::Registry& r = *level.registry;
  if (extras.contains("path")) {
    const gameplay::PathFollower follower = reader.path(extras["path"]);
    for (auto& [e, m] : entities) {
      gameplay::PathFollower f = follower;
      f.local = m;  // the entry's placement rides on the path frame
      r.emplace<gameplay::PathFollower>(e, std::move(f));
    }
  }
  const std::string script = reader.string(extras, "script");
  const std::string clip = reader.string(extras, "animation");
  std::map<std::string, std::string> params;
  if (extras.contains("params")) {
    if (!extras["params"].is_object()) reader.fail("extras.params: expected an object");
    for (const auto& [key, value] : extras["params"].items())
      params[key] = value.is_string() ? value.get<std::string>() : value.dump();
  }
  bool destroyable = false;  // halogen.destroy may remove it (scripts::ScriptDestroyable)
  if (extras.contains("destroyable")) {
    if (!extras["destroyable"].is_boolean()) reader.fail("extras.destroyable: expected true or false");
    destroyable = extras["destroyable"].get<bool>();
  }
  if (const std::string parent = reader.string(extras, "parent"); !parent.empty())
    for (auto& [e, m] : entities) parents.push_back({e, parent, reader.where});
  for (auto& [e, m] : entities) {
    if (destroyable) r.emplace<scripts::ScriptDestroyable>(e);
    if (!script.empty()) level.scripts.push_back({e, script, params});
    if (!clip.empty()) level.animations.push_back({e, clip});
  }
}

// One entity (or a repeated entry's several) per scene object, in file order: named, linked
// under its glTF parent, its extras applied; the instances' and lights' entities exist already.
void add_objects(Level& level, const render::LoadedScene& scene, const std::vector<ecs::Entity>& instance_entity,
                 const std::vector<ecs::Entity>& light_entity, const std::vector<glm::mat4>& light_placement,
                 std::vector<PendingParent>& parents, std::vector<NodeDecal>& decals) {
  ecs::Registry& r = *level.registry;
  std::vector<ecs::Entity> object_entity(scene.objects.size(), ecs::null_entity);  // each object's first
  std::vector<glm::mat4> object_placement(scene.objects.size(), glm::mat4(1.0f));  // and where the file put it
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const render::SceneObject& obj = scene.objects[o];
    const ExtrasReader reader{scene.source, obj.origin.empty() ? kind_name(obj.kind) + " '" + obj.name + "' (entry " +
                                                                     std::to_string(o) + ")"
                                                               : obj.origin};
    const bool light = obj.kind == render::SceneObject::Kind::light;
    std::vector<std::pair<ecs::Entity, glm::mat4>> entities;  // with their placement
    if (obj.kind == render::SceneObject::Kind::node) {  // a glTF level's empty: a place in the hierarchy
      const ecs::Entity e = r.create();
      r.emplace<gameplay::Transform>(e, gameplay::transform_from(obj.world));
      r.emplace<gameplay::WorldTransform>(e);
      entities.emplace_back(e, obj.world);
    }
    for (uint32_t k = obj.first; k < obj.first + obj.count; ++k) {
      if (light)
        entities.emplace_back(light_entity.at(k), light_placement.at(k));
      else
        entities.emplace_back(instance_entity.at(k), scene.asset.instances.at(k).world);
    }
    if (!entities.empty()) object_entity[o] = entities.front().first, object_placement[o] = entities.front().second;
    if (obj.parent >= 0 && !ecs::is_null(object_entity.at(static_cast<std::size_t>(obj.parent)))) {
      const auto up = static_cast<std::size_t>(obj.parent);
      for (auto& [e, m] : entities)
        parents.push_back({e, "", reader.where, object_entity[up], glm::inverse(glm::dmat4(object_placement[up])) * glm::dmat4(m)});
    }
    if (!obj.name.empty())
      for (auto& [e, m] : entities) r.emplace<gameplay::NameComponent>(e, gameplay::NameComponent{obj.name});
    if (obj.extras.empty()) continue;
    json extras;
    try {
      extras = json::parse(obj.extras);
    } catch (const json::exception& e) {
      reader.fail(std::string("extras: ") + e.what());
    }
    if (!obj.origin.empty() && !extras.is_object()) reader.fail("extras: expected an object");
    if (!obj.origin.empty() && !entities.empty()) apply_node_extras(level, reader, extras, entities.front().first, obj.world, decals);
    apply_entry_extras(level, reader, extras, entities, parents);
  }
}

}  // namespace

Level make_level(const render::LoadedScene& scene, float aspect, const std::string& level_json) {
  Level level;
  level.source = scene.source;
  level.asset = scene.asset;
  // Tree m draws mesh m (MeshRenderer::draw_tree = the instance's mesh); LOD levels are added at
  // the end, once the authored geometry is complete.
  const uint32_t loaded_meshes = static_cast<uint32_t>(level.asset.meshes.size());
  for (uint32_t m = 0; m < loaded_meshes; ++m) level.trees.push_back(render::single_mesh_tree(level.asset, m));
  ecs::Registry& r = *level.registry;
  const std::filesystem::path dir = std::filesystem::path(scene.source).parent_path();
  level.script_root = dir.string();

  std::vector<PendingParent> parents;  // extras "parent": linked once every entity exists
  // Entities of instances and lights, in file order; extras applied per object.
  std::vector<ecs::Entity> instance_entity(scene.asset.instances.size(), ecs::null_entity);
  std::vector<ecs::Entity> light_entity(scene.lights.size(), ecs::null_entity);
  std::vector<glm::mat4> light_placement(scene.lights.size());
  for (std::size_t i = 0; i < scene.asset.instances.size(); ++i) {
    const render::InstanceAsset& inst = scene.asset.instances[i];
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, gameplay::transform_from(inst.world));
    r.emplace<gameplay::WorldTransform>(e);
    r.emplace<gameplay::MeshRenderer>(e, gameplay::MeshRenderer{inst.mesh});
    instance_entity[i] = e;
  }
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const ecs::Entity e = r.create();
    light_placement[i] = light_matrix(scene.lights[i]);
    r.emplace<gameplay::Transform>(e, gameplay::transform_from(light_placement[i]));
    r.emplace<gameplay::WorldTransform>(e);
    r.emplace<gameplay::LightComponent>(e, gameplay::LightComponent{scene.lights[i], true});
    light_entity[i] = e;
  }
  std::vector<NodeDecal> node_decals;  // kinds looked up once the file's decal set is loaded
  add_objects(level, scene, instance_entity, light_entity, light_placement, parents, node_decals);
  level.instance_entities = instance_entity;
  {  // The weapon held in view: a placeholder (receiver and barrel) until the weapon pass lands.
    render::MaterialAsset gunmetal;
    gunmetal.name = "weapon placeholder";
    gunmetal.base_color = glm::vec4(0.08f, 0.08f, 0.09f, 1.0f);
    gunmetal.metallic = 0.8f;
    gunmetal.roughness = 0.35f;
    const uint32_t material = render::add_material(level.asset, gunmetal);
    const uint32_t mesh = render::add_box(level.asset, {0.02f, 0.028f, 0.13f}, glm::mat4(1.0f), material);
    level.asset.instances.pop_back();  // placed by the game each tick, not by the asset
    level.weapon_tree = static_cast<uint32_t>(level.trees.size());
    level.trees.push_back(render::single_mesh_tree(level.asset, mesh));
  }
  // glTF meshes get LOD levels (meshes of their own, appended to the asset); boxes are below
  // build_lod_tree's triangle minimum and stay single.
  level.authored_indices = level.asset.indices.size();
  const auto lod_start = std::chrono::steady_clock::now();
  for (uint32_t m = 0; m < loaded_meshes; ++m) level.trees[m] = render::build_lod_tree(level.asset, m);
  level.lod_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - lod_start).count();
  for (const render::DirectionalLight& sun : scene.suns)
    r.emplace<gameplay::SunComponent>(r.create(), gameplay::SunComponent{sun, true});
  if (scene.sky.enabled) r.emplace<gameplay::SkyComponent>(r.create(), gameplay::SkyComponent{scene.sky, true});
  // The level's post-processing: an entity only for a level that has a "post" (the others'
  // entity numbering, and so their replays' state hashes, stay as they were).
  if (render::post_active(scene.post))
    r.emplace<gameplay::PostProcessComponent>(r.create(), gameplay::PostProcessComponent{scene.post, true});
  gameplay::update_path_followers(r, 0.0f);  // path entities start on their path
  gameplay::update_world_transforms(r);

  const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
  level.camera.world = glm::inverse(glm::lookAt(scene.camera.position, scene.camera.target,
                                                std::abs(forward.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0)));
  level.camera.yfov = scene.camera.yfov;
  level.camera.aspect = aspect;
  level.camera.znear = scene.camera.znear;
  level.camera.zfar = scene.camera.zfar;
  level.ambient = scene.ambient;
  level.background = scene.background;
  if (!level.player.enabled) level.player.position = scene.camera.position;  // else a node's extras "player_start"

  json doc;  // the level file's
  if (!level_json.empty()) {
    const ExtrasReader reader{scene.source, "(top level)"};
    try {
      doc = json::parse(level_json);
    } catch (const json::exception& e) {
      reader.fail(e.what());
    }
    if (doc.contains("player")) {
      const json& p = doc["player"];
      if (!p.is_object()) ExtrasReader{scene.source, "player"}.fail("expected an object");
      level.player.enabled = true;
      if (p.contains("position")) level.player.position = ExtrasReader{scene.source, "player"}.vec3(p["position"], "position");
      for (const char* key : {"yaw_degrees", "pitch_degrees"})
        if (p.contains(key) && !(p[key].is_number() && std::isfinite(p[key].get<double>())))
          ExtrasReader{scene.source, "player"}.fail(std::string(key) + ": expected a number");
      if (p.contains("yaw_degrees")) level.player.yaw = glm::radians(p["yaw_degrees"].get<float>());
      if (p.contains("pitch_degrees")) level.player.pitch = glm::radians(p["pitch_degrees"].get<float>());
    }
    if (doc.contains("seed")) {
      if (!doc["seed"].is_number_unsigned()) ExtrasReader{scene.source, "seed"}.fail("expected a whole number >= 0");
      level.seed = doc["seed"].get<uint64_t>();
    }
    if (doc.contains("decals")) {  // {"set": path, "placed": [{kind, position, normal, size, depth}]}
      const ExtrasReader dr{scene.source, "decals"};
      const json& d = doc["decals"];
      if (!d.is_object() || !d.contains("set") || !d["set"].is_string())
        dr.fail("expected an object with \"set\": the decal set file");
      dr.only_keys(d, {"set", "placed"});
      try {
        level.decals = render::load_decal_set((dir / d["set"].get<std::string>()).lexically_normal().string());
      } catch (const render::Error& e) {
        dr.fail(e.what());  // the set's own message, with the level that names it
      }
      const int bullet = level.decals.find("bullet_hole");
      level.impact_decal = bullet >= 0 ? static_cast<uint32_t>(bullet) : 0u;
      const json placed = d.value("placed", json::array());
      if (!placed.is_array()) dr.fail("placed: expected an array");
      for (std::size_t i = 0; i < placed.size(); ++i) {
        const ExtrasReader pr{scene.source, "decals.placed[" + std::to_string(i) + "]"};
        const json& p = placed[i];
        if (!p.is_object()) pr.fail("expected an object");
        pr.only_keys(p, {"kind", "position", "normal", "size", "depth"});
        gameplay::DecalComponent decal;
        decal.material = decal_kind(level, pr, p, "");
        gameplay::Transform t;
        t.position = pr.vec3(p.value("position", json()), "position");
        decal.normal = pr.vec3(p.value("normal", json()), "normal");
        if (!(glm::length(decal.normal) > 1e-3f)) pr.fail("normal: must not be zero");
        read_decal_shape(pr, p, "", decal);
        const ecs::Entity e = r.create();
        r.emplace<gameplay::Transform>(e, t);
        r.emplace<gameplay::DecalComponent>(e, decal);  // lifetime 0: forever
      }
    }
    if (doc.contains("emitters")) add_emitters(level, doc["emitters"], scene.source, parents);
    if (doc.contains("scripts")) {
      const json& s = doc["scripts"];
      if (!s.is_array()) ExtrasReader{scene.source, "scripts"}.fail("expected an array of paths");
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (!s[i].is_string()) ExtrasReader{scene.source, "scripts[" + std::to_string(i) + "]"}.fail("expected a path");
        level.scripts.push_back({ecs::null_entity, s[i].get<std::string>(), {}});
      }
    }
  }
  for (const NodeDecal& d : node_decals) {
    gameplay::DecalComponent decal;
    decal.normal = glm::vec3(0.0f, 0.0f, 1.0f);  // the node's +Z: it projects down the node's -Z
    decal.material = decal_kind(level, d.reader, d.entry, "extras.decal.");
    read_decal_shape(d.reader, d.entry, "extras.decal.", decal);
    r.emplace<gameplay::DecalComponent>(d.entity, decal);  // lifetime 0: forever
  }
  apply_scene_extras(level, scene, doc);
  link_parents(level, parents, scene.source);
  if (scene.source.ends_with(".json")) add_baked_light(level, scene, level_json);
  return level;
}

ProbeCounts count_probes(const ecs::Registry& registry) {
  ProbeCounts c;
  if (const ecs::Pool<gameplay::ProbeComponent>* pool = registry.find_pool<gameplay::ProbeComponent>())
    for (const gameplay::ProbeComponent& p : pool->data()) c.probes += 1, c.baked += p.baked ? 1 : 0;
  return c;
}

Level load_level(const std::string& path, float aspect, const render::GltfOptions& gltf, render::ModelCache* models) {
  render::LoadedScene scene = render::load_scene_file(path, gltf, models);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return make_level(scene, aspect, text.str());
}

}  // namespace halogen::sandbox
