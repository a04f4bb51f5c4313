// See probe_file.h.
#include "halogen/bake/probe_file.h"

#include <xxhash.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>

#include "halogen/bake/error.h"
#include "halogen/render/host_image.h"

namespace halogen::bake {
namespace {

// Field by field (never whole structs: their padding bytes are not part of the content).
class Hasher {
 public:
  Hasher() : state_(XXH3_createState()) { XXH3_64bits_reset(state_); }
  ~Hasher() { XXH3_freeState(state_); }
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  void bytes(const void* p, std::size_t n) { XXH3_64bits_update(state_, p, n); }
  template <class T>
  void pod(const T& v) { bytes(&v, sizeof v); }
  void vec(const glm::vec3& v) { pod(v.x), pod(v.y), pod(v.z); }
  void vec(const glm::vec4& v) { pod(v.x), pod(v.y), pod(v.z), pod(v.w); }
  uint64_t digest() const { return XXH3_64bits_digest(state_); }

 private:
  XXH3_state_t* state_;
};

void hash_scene(Hasher& h, const render::SceneAsset& asset, const StaticLights& lights) {
  for (const render::Vertex& v : asset.vertices) h.vec(v.position), h.vec(v.normal), h.vec(v.tangent), h.pod(v.uv.x), h.pod(v.uv.y);
  h.bytes(asset.indices.data(), asset.indices.size() * sizeof(uint32_t));
  for (const render::MeshAsset& m : asset.meshes)
    for (const render::PrimitiveAsset& p : m.primitives)
    {
      h.pod(p.first_index), h.pod(p.index_count), h.pod(p.vertex_offset), h.pod(p.vertex_count), h.pod(p.material), h.pod(p.skin_first);
      h.pod(p.uv1.size());  // TEXCOORD_1: the lightmap UVs (version 2)
      for (const glm::vec2& uv : p.uv1) h.pod(uv.x), h.pod(uv.y);
    }
  for (const render::MaterialAsset& m : asset.materials) {
    h.vec(m.base_color), h.vec(m.emissive), h.pod(m.metallic), h.pod(m.roughness), h.pod(m.normal_scale);
    h.pod(m.occlusion_strength), h.pod(m.base_color_texture), h.pod(m.normal_texture), h.pod(m.metallic_roughness_texture);
    h.pod(m.occlusion_texture), h.pod(m.emissive_texture), h.pod(m.sun_occlusion), h.pod(m.double_sided), h.pod(m.alpha_mask);
    h.pod(m.alpha_cutoff), h.pod(m.alpha_blend);  // transparent surfaces let light through (version 2)
  }
  for (const render::TextureAsset& t : asset.textures)
    h.pod(t.image.width), h.pod(t.image.height), h.pod(t.srgb), h.bytes(t.image.pixels.data(), t.image.pixels.size());
  for (const render::InstanceAsset& i : asset.instances) {
    h.pod(i.mesh), h.pod(i.skin);
    for (int c = 0; c < 4; ++c) h.vec(i.world[c]);
  }
  for (const render::LocalLight& l : lights.lights) {
    h.pod(l.type), h.vec(l.position), h.pod(l.radius), h.vec(l.color), h.pod(l.intensity), h.vec(l.direction);
    h.pod(l.inner_angle), h.pod(l.outer_angle);
  }
  for (const render::DirectionalLight& s : lights.suns) h.vec(s.direction), h.vec(s.color), h.pod(s.intensity);
  h.pod(lights.sky.enabled), h.vec(lights.sky.zenith), h.vec(lights.sky.horizon), h.vec(lights.sky.ground), h.vec(lights.background);
}

}  // namespace

uint64_t probe_content_hash(const render::SceneAsset& asset, const StaticLights& lights, std::span<const glm::vec3> positions,
                            const ProbeBakeSettings& settings) {
  Hasher h;
  h.pod(kProbeFileVersion);
  hash_scene(h, asset, lights);
  for (const glm::vec3& p : positions) h.vec(p);
  h.pod(settings.samples), h.pod(settings.bounces), h.pod(settings.seed), h.pod(settings.direct_lights);
  return h.digest();
}

std::string hash_hex(uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

void write_probe_file(const std::string& path, const ProbeFile& file) {
  // The header's fields, then one probe per line: small, and a diff shows which probes moved.
  nlohmann::json header = {{"format", "halogen-probes"},
                           {"version", kProbeFileVersion},
                           {"content_hash", hash_hex(file.content_hash)},
                           {"samples", file.settings.samples},
                           {"bounces", file.settings.bounces},
                           {"seed", file.settings.seed},
                           {"direct_lights", file.settings.direct_lights},
                           {"seconds", file.seconds},
                           {"sh_order", "bands 0-2: Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2, Y2-1, Y20, Y21, Y22; RGB radiance"}};
  std::string text = header.dump(1);
  text.erase(text.find_last_not_of("\n}") + 1);
  text += ",\n \"probes\": [";
  for (std::size_t i = 0; i < file.probes.size(); ++i) {
    nlohmann::json sh = nlohmann::json::array();
    for (const glm::vec3& c : file.probes[i].c) sh.push_back({c.r, c.g, c.b});
    const glm::vec3 p = file.positions.at(i);
    text += (i ? ",\n  " : "\n  ") + nlohmann::json{{"position", {p.x, p.y, p.z}}, {"sh", sh}}.dump();
  }
  text += "\n ]\n}\n";
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("writing " + path + ": cannot open " + partial);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw Error("writing " + path + ": the write to " + partial + " failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw Error("writing " + path + ": renaming " + partial + " failed: " + ec.message());
  }
}

std::optional<ProbeFile> read_probe_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != "halogen-probes") throw Error("not a halogen-probes file");
    if (j.at("version").get<int>() != kProbeFileVersion)
      throw Error("version " + std::to_string(j.at("version").get<int>()) + ", this build reads " + std::to_string(kProbeFileVersion));
    ProbeFile f;
    f.content_hash = std::stoull(j.at("content_hash").get<std::string>(), nullptr, 16);
    f.settings.samples = j.at("samples").get<uint32_t>();
    f.settings.bounces = j.at("bounces").get<uint32_t>();
    f.settings.seed = j.at("seed").get<uint32_t>();
    f.settings.direct_lights = j.at("direct_lights").get<bool>();
    f.seconds = j.at("seconds").get<double>();
    for (const nlohmann::json& p : j.at("probes")) {
      const auto& pos = p.at("position");
      f.positions.push_back({pos.at(0).get<float>(), pos.at(1).get<float>(), pos.at(2).get<float>()});
      const auto& sh = p.at("sh");
      if (sh.size() != kShCoefficients) throw Error("a probe with " + std::to_string(sh.size()) + " coefficients, not 9");
      Sh9 s;
      for (int i = 0; i < kShCoefficients; ++i) s.c[i] = {sh[i].at(0).get<float>(), sh[i].at(1).get<float>(), sh[i].at(2).get<float>()};
      f.probes.push_back(s);
    }
    return f;
  } catch (const std::exception& e) {
    throw Error("probe file " + path + ": " + e.what());
  }
}

uint64_t lightmap_content_hash(const render::SceneAsset& asset, const StaticLights& lights, const LightmapSettings& settings) {
  Hasher h;
  h.pod(kLightmapFileVersion);
  hash_scene(h, asset, lights);
  h.pod(settings.texels_per_metre), h.pod(settings.page_size), h.pod(settings.padding), h.pod(settings.samples);
  h.pod(settings.bounces), h.pod(settings.sun_samples), h.pod(settings.sun_disc), h.pod(settings.seed);
  h.pod(settings.direct_lights);
  h.bytes(settings.parts.data(), settings.parts.size() * sizeof(uint32_t));
  return h.digest();
}

void write_lightmap_files(const std::string& stem, const Lightmap& map, uint64_t content_hash, const LightmapSettings& settings) {
  if (!map.complete) throw Error("lightmap for " + stem + " is incomplete (cancelled); nothing written");
  nlohmann::json pages = nlohmann::json::array();
  for (std::size_t p = 0; p < map.pages.size(); ++p) {
    const std::string path = stem + ".lightmap_" + std::to_string(p) + ".exr";
    const std::string partial = stem + ".lightmap_" + std::to_string(p) + ".partial.exr";
    // Half floats: the light's range and precision are those of the renderer's RGBA16F targets.
    render::HostImage half = map.pages[p];
    half.type = render::PixelType::f16;
    half.pixels.resize(map.pages[p].pixels.size() / 2);
    const auto* f = reinterpret_cast<const float*>(map.pages[p].pixels.data());
    auto* h = reinterpret_cast<uint16_t*>(half.pixels.data());
    for (std::size_t i = 0; i < half.pixels.size() / 2; ++i) h[i] = glm::packHalf1x16(f[i]);
    try {
      render::write_image(half, partial);
      std::filesystem::rename(partial, path);
    } catch (const std::exception& e) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw Error("writing " + path + ": " + e.what());
    }
    pages.push_back(std::filesystem::path(path).filename().string());
  }
  std::string charts = "[";
  for (std::size_t c = 0; c < map.layout.charts.size(); ++c) {
    const Chart& chart = map.layout.charts[c];
    nlohmann::json tris = nlohmann::json::array();
    uint32_t part = 0;
    for (uint32_t t = chart.first_triangle; t < chart.first_triangle + chart.triangle_count; ++t) {
      const ChartTriangle& ct = map.layout.triangles[t];
      part = ct.part;
      tris.push_back({ct.triangle, ct.uv[0].x, ct.uv[0].y, ct.uv[1].x, ct.uv[1].y, ct.uv[2].x, ct.uv[2].y});
    }
    charts += (c ? ",\n  " : "\n  ") + nlohmann::json{{"part", part}, {"page", chart.page}, {"origin", {chart.origin.x, chart.origin.y}},
                                                     {"size", {chart.size.x, chart.size.y}}, {"triangles", tris}}
                                               .dump();
  }
  charts += "\n ]";
  nlohmann::json header = {{"format", "halogen-lightmap"}, {"version", kLightmapFileVersion},
                           {"content_hash", hash_hex(content_hash)}, {"texels_per_metre", settings.texels_per_metre},
                           {"page_size", map.layout.page_size}, {"samples", settings.samples}, {"bounces", settings.bounces},
                           {"sun_samples", settings.sun_samples}, {"padding", settings.padding},
                           {"sun_disc", settings.sun_disc}, {"seed", settings.seed}, {"direct_lights", settings.direct_lights}, {"seconds", map.seconds}, {"pages", pages},
                           {"channels", "RGB: light reaching the surface (sky, bounces; the local lights' direct light with direct_lights), A: sun occlusion"},
                           {"triangles", "per chart: [triangle of the part, u0, v0, u1, v1, u2, v2] in texels of its page"}};
  std::string text = header.dump(1);
  text.erase(text.find_last_not_of("\n}") + 1);
  text += ",\n \"charts\": " + charts + "\n}\n";
  const std::string path = stem + ".lightmap.json", partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw Error("writing " + path + ": the write to " + partial + " failed");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw Error("writing " + path + ": renaming " + partial + " failed: " + ec.message());
}

std::optional<uint64_t> read_lightmap_hash(const std::string& stem) {
  std::ifstream in(stem + ".lightmap.json", std::ios::binary);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "halogen-lightmap" ||
      j.value("version", 0) != kLightmapFileVersion || !j.contains("content_hash") || !j["content_hash"].is_string())
    return std::nullopt;
  return std::stoull(j["content_hash"].get<std::string>(), nullptr, 16);
}

}  // namespace halogen::bake
