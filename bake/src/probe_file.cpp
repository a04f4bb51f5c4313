// See probe_file.h.
#include "halogen/bake/probe_file.h"

#include <xxhash.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "halogen/bake/error.h"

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

}  // namespace

uint64_t probe_content_hash(const render::SceneAsset& asset, const StaticLights& lights, std::span<const glm::vec3> positions,
                            const ProbeBakeSettings& settings) {
  Hasher h;
  h.pod(kProbeFileVersion);
  for (const render::Vertex& v : asset.vertices) h.vec(v.position), h.vec(v.normal), h.vec(v.tangent), h.pod(v.uv.x), h.pod(v.uv.y);
  h.bytes(asset.indices.data(), asset.indices.size() * sizeof(uint32_t));
  for (const render::MeshAsset& m : asset.meshes)
    for (const render::PrimitiveAsset& p : m.primitives)
      h.pod(p.first_index), h.pod(p.index_count), h.pod(p.vertex_offset), h.pod(p.vertex_count), h.pod(p.material), h.pod(p.skin_first);
  for (const render::MaterialAsset& m : asset.materials) {
    h.vec(m.base_color), h.vec(m.emissive), h.pod(m.metallic), h.pod(m.roughness), h.pod(m.normal_scale);
    h.pod(m.occlusion_strength), h.pod(m.base_color_texture), h.pod(m.normal_texture), h.pod(m.metallic_roughness_texture);
    h.pod(m.occlusion_texture), h.pod(m.emissive_texture), h.pod(m.sun_occlusion), h.pod(m.double_sided), h.pod(m.alpha_mask);
    h.pod(m.alpha_cutoff);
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
  for (const glm::vec3& p : positions) h.vec(p);
  h.pod(settings.samples), h.pod(settings.bounces), h.pod(settings.seed);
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

}  // namespace halogen::bake
