// See level_bake.h.
#include "halogen/bake/level_bake.h"

#include <cmath>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "halogen/bake/error.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"

namespace halogen::bake {
namespace {

}  // namespace

bool listed_probe_positions(const render::LoadedScene& scene, const std::string& level_json, std::vector<glm::vec3>& out) {
  const std::string& path = scene.source;
  bool listed = false;
  const nlohmann::json j = nlohmann::json::parse(level_json, nullptr, false, true);
  if (!j.is_discarded() && j.is_object() && j.contains("probes")) {
    listed = true;
    const nlohmann::json& list = j["probes"];
    if (!list.is_array()) throw Error("'" + path + "': probes: expected an array of [x, y, z]");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const nlohmann::json& p = list[i];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
        throw Error("'" + path + "': probes[" + std::to_string(i) + "]: expected [x, y, z]");
      out.push_back({p[0].get<float>(), p[1].get<float>(), p[2].get<float>()});
      if (!std::isfinite(out.back().x) || !std::isfinite(out.back().y) || !std::isfinite(out.back().z))
        throw Error("'" + path + "': probes[" + std::to_string(i) + "]: not finite");
    }
  }
  // A glTF level's nodes marked "probe": true (a content tool's empties), where they stand.
  for (const render::SceneObject& o : scene.objects) {
    if (o.origin.empty() || o.extras.empty()) continue;
    const nlohmann::json extras = nlohmann::json::parse(o.extras, nullptr, false);
    if (extras.is_discarded() || !extras.is_object() || !extras.contains("probe")) continue;
    if (!extras["probe"].is_boolean()) throw Error("'" + path + "': " + o.origin + ": extras.probe: expected true or false");
    if (!extras["probe"].get<bool>()) continue;
    const glm::vec3 at(o.world[3]);
    if (!std::isfinite(at.x) || !std::isfinite(at.y) || !std::isfinite(at.z))
      throw Error("'" + path + "': " + o.origin + ": extras.probe: the node's position is not finite");
    out.push_back(at);
    listed = true;
  }
  return listed;
}

std::vector<uint32_t> lightmap_parts(const render::LoadedScene& scene) {
  std::vector<bool> is_box(scene.asset.instances.size(), false);
  for (const render::SceneObject& o : scene.objects)
    if (o.kind == render::SceneObject::Kind::box)
      for (uint32_t i = o.first; i < o.first + o.count && i < is_box.size(); ++i) is_box[i] = true;
  std::vector<uint32_t> instance_of_part, out;
  const std::vector<render::DrawPart> parts = TraceScene::instance_parts(scene.asset, &instance_of_part);
  std::vector<const render::PrimitiveAsset*> primitives;  // GpuScene order, as DrawPart::primitive
  for (const render::MeshAsset& mesh : scene.asset.meshes)
    for (const render::PrimitiveAsset& p : mesh.primitives) primitives.push_back(&p);
  for (uint32_t p = 0; p < instance_of_part.size(); ++p) {
    const render::PrimitiveAsset& prim = *primitives.at(parts[p].primitive);
    if (is_box[instance_of_part[p]] || (!prim.uv1.empty() && prim.uv1.size() == prim.vertex_count)) out.push_back(p);
  }
  return out;
}

std::string bake_stem(const std::string& level) {
  return level.size() > 5 && level.ends_with(".json") ? level.substr(0, level.size() - 5) : level;
}

ProbeBakeSettings level_probe_settings() {
  ProbeBakeSettings s;
  s.direct_lights = false;
  return s;
}

LightmapSettings level_lightmap_settings() {
  LightmapSettings s;
  s.direct_lights = false;
  s.bounces = ProbeBakeSettings{}.bounces;  // the command bakes both with --bounces (2)
  return s;
}

LevelBake prepare_level_bake(const std::string& level, const ProbeBakeSettings& settings, float spacing, uint32_t max_probes) {
  LevelBake b;
  b.scene = render::load_scene_file(level);
  std::ifstream in(level);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  b.listed = listed_probe_positions(b.scene, text, b.positions);
  if (!b.listed) b.positions = probe_grid(b.scene.asset.world_bounds(), spacing, 0.5f, max_probes);
  b.lights = {b.scene.lights, b.scene.suns, b.scene.sky, b.scene.background};
  b.settings = settings;
  b.content_hash = probe_content_hash(b.scene.asset, b.lights, b.positions, settings);
  const std::string stem = bake_stem(level);
  b.probe_file = stem + ".probes.json";
  b.lightmap_stem = stem;
  b.lightmap_parts = lightmap_parts(b.scene);
  return b;
}

}  // namespace halogen::bake
