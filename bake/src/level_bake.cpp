// See level_bake.h.
#include "halogen/bake/level_bake.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "halogen/bake/error.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"

namespace halogen::bake {
namespace {

// The file's "probes": false when it has none; throws naming the entry that is not [x, y, z].
bool listed_probes(const std::string& path, std::vector<glm::vec3>& out) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false, true);
  if (j.is_discarded() || !j.is_object() || !j.contains("probes")) return false;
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
  return true;
}

}  // namespace

LevelBake prepare_level_bake(const std::string& level, const ProbeBakeSettings& settings, float spacing, uint32_t max_probes) {
  LevelBake b;
  b.scene = render::load_scene_file(level);
  b.listed = listed_probes(level, b.positions);
  if (!b.listed) b.positions = probe_grid(b.scene.asset.world_bounds(), spacing, 0.5f, max_probes);
  b.lights = {b.scene.lights, b.scene.suns, b.scene.sky, b.scene.background};
  b.settings = settings;
  b.content_hash = probe_content_hash(b.scene.asset, b.lights, b.positions, settings);
  const std::string stem = level.size() > 5 && level.ends_with(".json") ? level.substr(0, level.size() - 5) : level;
  b.probe_file = stem + ".probes.json";
  b.lightmap_stem = stem;
  std::vector<bool> is_box(b.scene.asset.instances.size(), false);
  for (const render::SceneObject& o : b.scene.objects)
    if (o.kind == render::SceneObject::Kind::box)
      for (uint32_t i = o.first; i < o.first + o.count && i < is_box.size(); ++i) is_box[i] = true;
  std::vector<uint32_t> instance_of_part;
  TraceScene::instance_parts(b.scene.asset, &instance_of_part);
  for (uint32_t p = 0; p < instance_of_part.size(); ++p)
    if (is_box[instance_of_part[p]]) b.box_parts.push_back(p);
  return b;
}

}  // namespace halogen::bake
