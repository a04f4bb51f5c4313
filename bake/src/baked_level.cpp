// See baked_level.h.
#include "halogen/bake/baked_level.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "halogen/bake/error.h"
#include "halogen/bake/level_bake.h"
#include "halogen/bake/probe_file.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/error.h"

namespace halogen::bake {
namespace {

StaticLights lights_of(const render::LoadedScene& scene) { return {scene.lights, scene.suns, scene.sky, scene.background}; }

std::string rebake_hint(const render::LoadedScene& scene) {
  return "; run `build/tools/halogen_bake " + scene.source + "` to bake it; the level runs without it";
}

// The parts of the bake's TraceScene (instance_parts order) as (instance, primitive in its mesh).
std::vector<std::pair<uint32_t, uint32_t>> part_primitives(const render::SceneAsset& asset) {
  std::vector<uint32_t> instance_of_part;
  TraceScene::instance_parts(asset, &instance_of_part);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (std::size_t p = 0; p < instance_of_part.size(); ++p) {
    const uint32_t prim = p > 0 && instance_of_part[p - 1] == instance_of_part[p] ? out.back().second + 1 : 0;
    out.emplace_back(instance_of_part[p], prim);
  }
  return out;
}

// Fills lp.vertex_uv and vertex_page where every corner at a vertex agrees (else leaves them
// empty); false when the primitive has an index beyond its vertices.
bool vertex_uvs(const render::SceneAsset& asset, render::LightmapPart& lp) {
  const render::InstanceAsset& inst = asset.instances[lp.instance];
  const render::PrimitiveAsset& prim = asset.meshes[inst.mesh].primitives[lp.primitive];
  std::vector<glm::vec2> uv(prim.vertex_count, glm::vec2(-1.0f));
  std::vector<uint32_t> page(prim.vertex_count, render::LightmapPart::kNoPage);
  for (uint32_t t = 0; t < lp.triangle_page.size(); ++t) {
    if (lp.triangle_page[t] == render::LightmapPart::kNoPage) continue;
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = asset.indices[prim.first_index + 3 * t + c];
      if (v >= prim.vertex_count) return false;
      const glm::vec2 w = lp.corner_uv[3 * t + c];
      if (page[v] == render::LightmapPart::kNoPage) {
        page[v] = lp.triangle_page[t], uv[v] = w;
      } else if (page[v] != lp.triangle_page[t] || glm::any(glm::greaterThan(glm::abs(uv[v] - w), glm::vec2(1e-6f)))) {
        return true;  // a seam: corners only
      }
    }
  }
  lp.vertex_uv = std::move(uv), lp.vertex_page = std::move(page);
  return true;
}

// The lightmap files named by out.file into `out` (state baked), or the reason they are not usable.
void read_lightmaps(const render::LoadedScene& scene, LevelLightmaps& out) {
  std::ifstream in(out.file, std::ios::binary);
  if (!in) {
    out.state = BakeState::missing;
    out.message = out.file + " is missing" + rebake_hint(scene);
    return;
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  auto corrupt = [&](const std::string& why) {
    out.state = BakeState::corrupt;
    out.message = out.file + " is corrupt (" + why + ")" + rebake_hint(scene);
    out.set = {};
  };
  if (j.is_discarded() || !j.is_object()) return corrupt("not JSON");
  try {
    if (j.at("format") != "halogen-lightmap") return corrupt("not a halogen-lightmap file");
    if (j.at("version").get<int>() != kLightmapFileVersion) {
      out.state = BakeState::stale;
      out.message = out.file + " is stale (format version " + std::to_string(j.at("version").get<int>()) +
                    ", this build reads " + std::to_string(kLightmapFileVersion) + ")" + rebake_hint(scene);
      return;
    }
    LightmapSettings settings;
    settings.texels_per_metre = j.at("texels_per_metre").get<float>();
    settings.page_size = j.at("page_size").get<uint32_t>();
    settings.samples = j.at("samples").get<uint32_t>();
    settings.bounces = j.at("bounces").get<uint32_t>();
    settings.sun_samples = j.at("sun_samples").get<uint32_t>();
    settings.padding = j.at("padding").get<uint32_t>();
    settings.sun_disc = j.at("sun_disc").get<float>();
    settings.seed = j.at("seed").get<uint32_t>();
    settings.direct_lights = j.at("direct_lights").get<bool>();
    settings.parts = lightmap_parts(scene);
    const uint64_t file_hash = std::stoull(j.at("content_hash").get<std::string>(), nullptr, 16);
    const uint64_t hash = lightmap_content_hash(scene.asset, lights_of(scene), settings);
    if (file_hash != hash) {
      out.state = BakeState::stale;
      out.message = out.file + " is stale (baked for content " + hash_hex(file_hash) + ", the level's is " + hash_hex(hash) + ")" +
                    rebake_hint(scene);
      return;
    }
    const uint32_t size = settings.page_size;
    if (size == 0 || size > 16384) return corrupt("page_size " + std::to_string(size));
    const std::filesystem::path dir = std::filesystem::path(out.file).parent_path();
    for (const nlohmann::json& page : j.at("pages")) {
      const std::string path = (dir / page.get<std::string>()).string();
      render::HostImage image;
      try {
        image = render::read_image(path, render::PixelType::f32);
      } catch (const render::Error& e) {
        return corrupt(std::string("page: ") + e.what());
      }
      if (image.width != size || image.height != size)
        return corrupt(path + " is " + std::to_string(image.width) + " x " + std::to_string(image.height) + ", not " +
                       std::to_string(size) + " square");
      out.set.pages.push_back(std::move(image));
    }
    out.set.page_size = size;
    // Per chart: its part, page and triangles' corner UVs (texels), checked against the level.
    const auto parts = part_primitives(scene.asset);
    std::vector<int32_t> part_slot(parts.size(), -1);
    for (const nlohmann::json& chart : j.at("charts")) {
      const uint32_t part = chart.at("part").get<uint32_t>(), page = chart.at("page").get<uint32_t>();
      if (part >= parts.size()) return corrupt("a chart of part " + std::to_string(part) + ", the level has " + std::to_string(parts.size()));
      if (page >= out.set.pages.size()) return corrupt("a chart on page " + std::to_string(page) + " of " + std::to_string(out.set.pages.size()));
      const auto [instance, primitive] = parts[part];
      const render::InstanceAsset& inst = scene.asset.instances[instance];
      const render::PrimitiveAsset& prim = scene.asset.meshes[inst.mesh].primitives[primitive];
      const uint32_t triangles = prim.index_count / 3;
      if (part_slot[part] < 0) {
        part_slot[part] = static_cast<int32_t>(out.set.parts.size());
        render::LightmapPart lp;
        lp.instance = instance;
        lp.primitive = primitive;
        lp.triangle_page.assign(triangles, render::LightmapPart::kNoPage);
        lp.corner_uv.assign(std::size_t(triangles) * 3, glm::vec2(0.0f));
        out.set.parts.push_back(std::move(lp));
      }
      render::LightmapPart& lp = out.set.parts[std::size_t(part_slot[part])];
      for (const nlohmann::json& t : chart.at("triangles")) {
        const uint32_t tri = t.at(0).get<uint32_t>();
        if (tri >= triangles) return corrupt("triangle " + std::to_string(tri) + " of part " + std::to_string(part) + "'s " + std::to_string(triangles));
        lp.triangle_page[tri] = page;
        for (int c = 0; c < 3; ++c) {
          const glm::vec2 uv(t.at(1 + 2 * c).get<float>(), t.at(2 + 2 * c).get<float>());
          if (!(uv.x >= 0.0f && uv.y >= 0.0f && uv.x <= float(size) && uv.y <= float(size)))
            return corrupt("a UV outside its page in part " + std::to_string(part));
          lp.corner_uv[3 * std::size_t(tri) + c] = uv / float(size);
        }
      }
    }
    // Per-vertex UVs where every corner at a vertex agrees.
    for (render::LightmapPart& lp : out.set.parts)
      if (!vertex_uvs(scene.asset, lp)) return corrupt("the level's part has an index beyond its vertices");
    out.state = BakeState::baked;
    out.message.clear();
  } catch (const std::exception& e) {  // a missing field, a wrong type, a bad hash string
    return corrupt(e.what());
  }
}

}  // namespace

const char* bake_state_name(BakeState state) {
  switch (state) {
    case BakeState::baked: return "baked";
    case BakeState::missing: return "missing";
    case BakeState::stale: return "stale";
    case BakeState::corrupt: return "corrupt";
  }
  return "?";
}

LevelProbes load_level_probes(const render::LoadedScene& scene, const std::string& level_json) {
  LevelProbes out;
  out.file = bake_stem(scene.source) + ".probes.json";
  const bool listed = listed_probe_positions(scene, level_json, out.positions);
  if (!listed) out.positions = probe_grid(scene.asset.world_bounds(), kDefaultProbeSpacing, 0.5f, kDefaultMaxProbes);
  out.radius = kDefaultProbeSpacing;
  const nlohmann::json doc = nlohmann::json::parse(level_json, nullptr, false, true);
  if (doc.is_object() && doc.contains("probe_radius")) {
    const nlohmann::json& r = doc["probe_radius"];
    if (!r.is_number() || !(r.get<float>() > 0.0f && r.get<float>() <= 1000.0f))
      throw Error("'" + scene.source + "': probe_radius: expected metres in (0, 1000]");
    out.radius = r.get<float>();
  }
  if (out.positions.empty()) {  // nothing to place probes at: nothing to warn about
    out.state = BakeState::baked;
    return out;
  }
  std::optional<ProbeFile> file;
  try {
    file = read_probe_file(out.file);
  } catch (const Error& e) {
    out.state = BakeState::corrupt;
    out.message = std::string(e.what()) + " (corrupt)" + rebake_hint(scene);
    return out;
  }
  if (!file) {
    out.state = BakeState::missing;
    out.message = out.file + " is missing" + rebake_hint(scene);
    return out;
  }
  if (file->positions.size() != file->probes.size()) {
    out.state = BakeState::corrupt;
    out.message = out.file + " is corrupt (positions and probes differ in number)" + rebake_hint(scene);
    return out;
  }
  const StaticLights lights = lights_of(scene);
  const uint64_t hash = probe_content_hash(scene.asset, lights, out.positions, file->settings);
  if (hash == file->content_hash && file->positions.size() == out.positions.size()) {
    out.sh = file->probes;
  } else if (!listed && probe_content_hash(scene.asset, lights, file->positions, file->settings) == file->content_hash) {
    out.positions = file->positions;  // a grid baked at other settings: the file's hash vouches for it
    out.sh = file->probes;
  } else {
    out.state = BakeState::stale;
    out.message = out.file + " is stale (baked for content " + hash_hex(file->content_hash) + ", the level's is " + hash_hex(hash) +
                  ")" + rebake_hint(scene);
    return out;
  }
  out.state = BakeState::baked;
  return out;
}

LevelLightmaps load_level_lightmaps(const render::LoadedScene& scene) {
  LevelLightmaps out;
  out.file = bake_stem(scene.source) + ".lightmap.json";
  if (lightmap_parts(scene).empty()) {  // no boxes: nothing is lightmapped, nothing to warn about
    out.state = BakeState::baked;
    return out;
  }
  read_lightmaps(scene, out);
  return out;
}

}  // namespace halogen::bake
