// See scene_description.h. Every field is checked on the way in, so a bad file fails with
// the file name and the field, not deep inside the renderer.
#include "halogen/render/scene_description.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "halogen/render/draw_tree.h"
#include "halogen/render/error.h"
#include "halogen/render/gltf_level.h"
#include "halogen/render/host_image.h"
#include "halogen/render/procedural.h"
#include "halogen/render/transparent.h"

namespace halogen::render {
namespace {

using nlohmann::json;

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error("scene '" + file + "': " + where + ": " + what);
  }
  float number(const json& j, const std::string& where, float fallback, float min = -INFINITY,
               float max = INFINITY) const {
    if (j.is_null()) return fallback;
    if (!j.is_number()) fail(where, "expected a number");
    const float v = j.get<float>();
    if (!std::isfinite(v) || v < min || v > max)
      fail(where, "expected a finite number in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                      j.dump());
    return v;
  }
  glm::vec3 vec3(const json& j, const std::string& where, glm::vec3 fallback) const {
    if (j.is_null()) return fallback;
    if (!j.is_array() || j.size() != 3) fail(where, "expected an array of 3 numbers");
    return {number(j[0], where + "[0]", 0), number(j[1], where + "[1]", 0), number(j[2], where + "[2]", 0)};
  }
  static json at(const json& j, const char* key) { return j.is_object() && j.contains(key) ? j[key] : json(); }
};

glm::mat4 placement(const Reader& r, const json& j, const std::string& where) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), r.vec3(Reader::at(j, "position"), where + ".position", glm::vec3(0)));
  m = glm::rotate(m, glm::radians(r.number(Reader::at(j, "rotation_y_degrees"), where + ".rotation_y_degrees", 0)),
                  glm::vec3(0, 1, 0));
  const float s = r.number(Reader::at(j, "scale"), where + ".scale", 1.0f, limits::kMinScale, limits::kMaxScale);
  return glm::scale(m, glm::vec3(s));
}

// "repeat": {"count": [nx, ny, nz], "step": [dx, dy, dz]}: the entry is placed once per grid
// cell, offset by step * cell (component-wise); {"count": n, "step": [dx, dy, dz]}: a line,
// copy k offset by k * step (stairs, diagonal rows). Absent: one placement, no offset.
std::vector<glm::vec3> repeat_offsets(const Reader& r, const json& j, const std::string& where) {
  const json rep = Reader::at(j, "repeat");
  if (rep.is_null()) return {glm::vec3(0.0f)};
  if (!rep.is_object()) r.fail(where + ".repeat", "expected an object with count and step");
  if (Reader::at(rep, "count").is_number()) {  // a line: copy k at k * step
    const float n = r.number(Reader::at(rep, "count"), where + ".repeat.count", 1.0f, 1.0f, 100000.0f);
    if (n != std::floor(n)) r.fail(where + ".repeat.count", "expected a whole number");
    const glm::vec3 step = r.vec3(Reader::at(rep, "step"), where + ".repeat.step", glm::vec3(0.0f));
    std::vector<glm::vec3> out;
    for (int k = 0; k < int(n); ++k) out.push_back(step * float(k));
    return out;
  }
  const glm::vec3 count = r.vec3(Reader::at(rep, "count"), where + ".repeat.count", glm::vec3(1.0f));
  const glm::vec3 step = r.vec3(Reader::at(rep, "step"), where + ".repeat.step", glm::vec3(0.0f));
  for (int a = 0; a < 3; ++a)
    if (count[a] < 1.0f || count[a] != std::floor(count[a]) || count[a] > 1000.0f)
      r.fail(where + ".repeat.count", "expected three whole numbers in [1, 1000]");
  if (count.x * count.y * count.z > 100000.0f) r.fail(where + ".repeat.count", "more than 100000 copies");
  std::vector<glm::vec3> out;
  for (int z = 0; z < int(count.z); ++z)
    for (int y = 0; y < int(count.y); ++y)
      for (int x = 0; x < int(count.x); ++x) out.push_back(step * glm::vec3(float(x), float(y), float(z)));
  return out;
}

// The entry's "name" (copies of a repeated entry get _0, _1, ...) and its "extras" object,
// kept as JSON text for the layers above (gameplay reads scripts, paths and such from it).
SceneObject scene_object(const Reader& r, const json& j, const std::string& where, SceneObject::Kind kind,
                         std::size_t copy, std::size_t copies) {
  SceneObject o;
  o.kind = kind;
  const json name = Reader::at(j, "name");
  if (!name.is_null() && !name.is_string()) r.fail(where + ".name", "expected a string");
  if (name.is_string()) {
    o.name = name.get<std::string>();
    if (copies > 1) o.name.append("_").append(std::to_string(copy));
  }
  const json extras = Reader::at(j, "extras");
  if (!extras.is_null() && !extras.is_object()) r.fail(where + ".extras", "expected an object");
  if (extras.is_object()) o.extras = extras.dump();
  return o;
}

}  // namespace

void append_asset(SceneAsset& dst, const SceneAsset& src, const glm::mat4& transform) {
  const auto vertex_base = static_cast<int32_t>(dst.vertices.size());
  const auto index_base = static_cast<uint32_t>(dst.indices.size());
  const auto material_base = static_cast<uint32_t>(dst.materials.size());
  const auto texture_base = static_cast<int32_t>(dst.textures.size());
  const auto mesh_base = static_cast<uint32_t>(dst.meshes.size());
  dst.vertices.insert(dst.vertices.end(), src.vertices.begin(), src.vertices.end());
  dst.indices.insert(dst.indices.end(), src.indices.begin(), src.indices.end());
  dst.textures.insert(dst.textures.end(), src.textures.begin(), src.textures.end());
  for (MaterialAsset m : src.materials) {
    for (int32_t* t : {&m.base_color_texture, &m.normal_texture, &m.metallic_roughness_texture, &m.occlusion_texture,
                       &m.emissive_texture})
      if (*t != kNoTexture) *t += texture_base;
    dst.materials.push_back(m);
  }
  const auto skin_vertex_base = static_cast<int32_t>(dst.skin_vertices.size());
  const auto node_base = static_cast<int32_t>(dst.nodes.size());
  const auto skin_base = static_cast<int32_t>(dst.skins.size());
  for (MeshAsset mesh : src.meshes) {
    for (PrimitiveAsset& p : mesh.primitives) {
      p.first_index += index_base;
      p.vertex_offset += vertex_base;
      p.material += material_base;
      if (p.skin_first >= 0) p.skin_first += skin_vertex_base;
    }
    dst.meshes.push_back(std::move(mesh));
  }
  // Skinned vertices are in the skeleton's space; the instance's world (identity, then
  // `transform`) places them, as it places rigid instances.
  dst.skin_vertices.insert(dst.skin_vertices.end(), src.skin_vertices.begin(), src.skin_vertices.end());
  for (NodeAsset n : src.nodes) {
    if (n.parent >= 0) n.parent += node_base;
    dst.nodes.push_back(std::move(n));
  }
  for (SkinAsset s : src.skins) {
    for (uint32_t& j : s.joints) j += static_cast<uint32_t>(node_base);
    dst.skins.push_back(std::move(s));
  }
  for (AnimationAsset a : src.animations) {
    for (AnimationChannel& c : a.channels) c.node += static_cast<uint32_t>(node_base);
    dst.animations.push_back(std::move(a));
  }
  for (const InstanceAsset& i : src.instances)
    dst.instances.push_back({i.mesh + mesh_base, transform * i.world, i.skin >= 0 ? i.skin + skin_base : -1});
  dst.warnings.insert(dst.warnings.end(), src.warnings.begin(), src.warnings.end());
  dst.files_read.insert(dst.files_read.end(), src.files_read.begin(), src.files_read.end());
}

namespace {

void read_camera(Reader& r, const json& doc, LoadedScene& scene) {
  const json cam = Reader::at(doc, "camera");
  scene.camera.position = r.vec3(Reader::at(cam, "position"), "camera.position", scene.camera.position);
  scene.camera.target = r.vec3(Reader::at(cam, "target"), "camera.target", scene.camera.target);
  scene.camera.yfov = glm::radians(r.number(Reader::at(cam, "fov_y_degrees"), "camera.fov_y_degrees", 45.0f, 1.0f, 170.0f));
  scene.camera.znear = r.number(Reader::at(cam, "near"), "camera.near", scene.camera.znear, 1e-5f, 1e5f);
  scene.camera.zfar = r.number(Reader::at(cam, "far"), "camera.far", scene.camera.zfar, scene.camera.znear * 1.001f, 1e9f);
  if (glm::length(scene.camera.target - scene.camera.position) < 1e-6f) r.fail("camera", "target equals position");
  scene.ambient = r.vec3(Reader::at(doc, "ambient"), "ambient", scene.ambient);
  scene.background = r.vec3(Reader::at(doc, "background"), "background", scene.background);

}

// Each model's glTF loaded once and placed at every repeat offset.
void read_models(Reader& r, const json& doc, const std::filesystem::path& dir, const GltfOptions& gltf_options,
                 ModelCache* cache, LoadedScene& scene) {
  const json models = Reader::at(doc, "models");
  for (std::size_t i = 0; i < models.size(); ++i) {
    const std::string where = "models[" + std::to_string(i) + "]";
    const json gltf = Reader::at(models[i], "gltf");
    if (!gltf.is_string()) r.fail(where + ".gltf", "expected a path (relative to the scene file)");
    const std::filesystem::path model = dir / gltf.get<std::string>();
    GltfOptions options = gltf_options;
    const json lenient = Reader::at(models[i], "lenient");
    if (!lenient.is_null() && !lenient.is_boolean()) r.fail(where + ".lenient", "expected true or false");
    if (lenient.is_boolean()) options.lenient = options.lenient || lenient.get<bool>();
    const std::shared_ptr<const SceneAsset> kept = cache ? cache->load(model.string(), options) : nullptr;
    const SceneAsset fresh = kept ? SceneAsset{} : load_gltf(model.string(), options);
    const SceneAsset& loaded = kept ? *kept : fresh;
    const glm::mat4 place = placement(r, models[i], where);
    const std::vector<glm::vec3> offsets = repeat_offsets(r, models[i], where);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      SceneObject o = scene_object(r, models[i], where, SceneObject::Kind::model, k, offsets.size());
      o.first = static_cast<uint32_t>(scene.asset.instances.size());
      append_asset(scene.asset, loaded, glm::translate(glm::mat4(1.0f), offsets[k]) * place);
      o.count = static_cast<uint32_t>(scene.asset.instances.size()) - o.first;
      scene.objects.push_back(std::move(o));
    }
  }

}

// A named material of the file's "materials" object: a MaterialAsset whose factors and
// textures boxes take, and how many metres one texture repeat spans on them.
struct NamedMaterial {
  MaterialAsset material;
  float tile_metres = 1.0f;
};

// Each texture file is read once per scene, however many materials name it.
int32_t scene_texture(const Reader& r, const std::filesystem::path& dir, const json& j, const std::string& where, bool srgb,
                      std::map<std::string, int32_t>& loaded, LoadedScene& scene) {
  if (j.is_null()) return kNoTexture;
  if (!j.is_string()) r.fail(where, "expected an image path (relative to the scene file)");
  const std::string path = (dir / j.get<std::string>()).lexically_normal().string();
  const std::string key = path + (srgb ? "#srgb" : "#linear");
  if (const auto it = loaded.find(key); it != loaded.end()) return it->second;
  TextureAsset t;
  t.name = path;
  t.srgb = srgb;
  try {
    t.image = read_image(path);
  } catch (const Error& e) {
    r.fail(where, e.what());
  }
  scene.asset.textures.push_back(std::move(t));
  if (std::find(scene.asset.files_read.begin(), scene.asset.files_read.end(), path) == scene.asset.files_read.end())
    scene.asset.files_read.push_back(path);
  const auto index = static_cast<int32_t>(scene.asset.textures.size() - 1);
  loaded.emplace(key, index);
  return index;
}

// "materials": {"NAME": {"color", "metallic", "roughness", "normal_scale", "occlusion_strength",
// "base_color_texture", "normal_texture", "metallic_roughness_texture", "occlusion_texture",
// "tile_metres"}}: glTF's factors times textures (docs/SCENES.md).
std::map<std::string, NamedMaterial> read_materials(const Reader& r, const json& doc, const std::filesystem::path& dir,
                                                    LoadedScene& scene) {
  std::map<std::string, NamedMaterial> out;
  const json materials = Reader::at(doc, "materials");
  if (materials.is_null()) return out;
  if (!materials.is_object()) r.fail("materials", "expected an object of named materials");
  static const std::set<std::string> kKeys = {"color", "metallic", "roughness", "normal_scale", "occlusion_strength",
                                              "base_color_texture", "normal_texture", "metallic_roughness_texture",
                                              "occlusion_texture", "tile_metres", "_comment"};
  std::map<std::string, int32_t> loaded;
  for (const auto& [name, j] : materials.items()) {
    if (name == "_comment") continue;
    const std::string where = "materials." + name;
    if (!j.is_object()) r.fail(where, "expected an object");
    for (const auto& [key, value] : j.items())
      if (!kKeys.contains(key)) r.fail(where + "." + key, "unknown key");
    NamedMaterial n;
    MaterialAsset& m = n.material;
    m.name = name;
    m.base_color = glm::vec4(r.vec3(Reader::at(j, "color"), where + ".color", glm::vec3(1.0f)), 1.0f);
    m.metallic = r.number(Reader::at(j, "metallic"), where + ".metallic", 1.0f, 0.0f, 1.0f);
    m.roughness = r.number(Reader::at(j, "roughness"), where + ".roughness", 1.0f, 0.0f, 1.0f);
    m.normal_scale = r.number(Reader::at(j, "normal_scale"), where + ".normal_scale", 1.0f, 0.0f, 10.0f);
    m.occlusion_strength = r.number(Reader::at(j, "occlusion_strength"), where + ".occlusion_strength", 1.0f, 0.0f, 1.0f);
    m.base_color_texture = scene_texture(r, dir, Reader::at(j, "base_color_texture"), where + ".base_color_texture", true, loaded, scene);
    m.normal_texture = scene_texture(r, dir, Reader::at(j, "normal_texture"), where + ".normal_texture", false, loaded, scene);
    m.metallic_roughness_texture = scene_texture(r, dir, Reader::at(j, "metallic_roughness_texture"),
                                                 where + ".metallic_roughness_texture", false, loaded, scene);
    m.occlusion_texture = scene_texture(r, dir, Reader::at(j, "occlusion_texture"), where + ".occlusion_texture", false, loaded, scene);
    // Textureless, a material's metallic factor is its metalness: 0 unless said.
    if (m.metallic_roughness_texture == kNoTexture && Reader::at(j, "metallic").is_null()) m.metallic = 0.0f;
    n.tile_metres = r.number(Reader::at(j, "tile_metres"), where + ".tile_metres", 1.0f, 1e-3f, 1e4f);
    out.emplace(name, std::move(n));
  }
  return out;
}

void read_boxes(Reader& r, const json& doc, const std::filesystem::path& dir, LoadedScene& scene) {
  const std::map<std::string, NamedMaterial> materials = read_materials(r, doc, dir, scene);
  const json boxes = Reader::at(doc, "boxes");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string where = "boxes[" + std::to_string(i) + "]";
    const json& b = boxes[i];
    // A box naming a material starts from it (its factors default to the material's); without
    // one, from a flat grey dielectric.
    MaterialAsset m;
    m.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    m.metallic = 0.0f;
    m.roughness = 0.7f;
    BoxUvs uvs;
    if (const json named = Reader::at(b, "material"); !named.is_null()) {
      if (!named.is_string()) r.fail(where + ".material", "expected the name of an entry of \"materials\"");
      const auto it = materials.find(named.get<std::string>());
      if (it == materials.end()) r.fail(where + ".material", "no material named '" + named.get<std::string>() + "' in \"materials\"");
      m = it->second.material;
      uvs = {it->second.tile_metres, true};
    }
    m.name = where;
    m.base_color = glm::vec4(r.vec3(Reader::at(b, "color"), where + ".color", glm::vec3(m.base_color)), 1.0f);
    m.metallic = r.number(Reader::at(b, "metallic"), where + ".metallic", m.metallic, 0.0f, 1.0f);
    m.roughness = r.number(Reader::at(b, "roughness"), where + ".roughness", m.roughness, 0.0f, 1.0f);
    m.emissive = r.vec3(Reader::at(b, "emissive"), where + ".emissive", glm::vec3(0.0f));
    m.sun_occlusion = r.number(Reader::at(b, "sun_occlusion"), where + ".sun_occlusion", 1.0f, 0.0f, 1.0f);
    // Below 1: an alpha-blended box (glass), drawn in the forward transparent pass.
    m.base_color.a = r.number(Reader::at(b, "opacity"), where + ".opacity", 1.0f, 0.0f, 1.0f);
    m.alpha_blend = m.base_color.a < 1.0f;
    const glm::vec3 half = r.vec3(Reader::at(b, "half_extents"), where + ".half_extents", glm::vec3(0.5f));
    if (glm::min(half.x, glm::min(half.y, half.z)) <= 0.0f) r.fail(where + ".half_extents", "every extent must be > 0");
    const uint32_t material = add_material(scene.asset, m);
    const glm::mat4 place = placement(r, b, where);
    const std::vector<glm::vec3> offsets = repeat_offsets(r, b, where);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      SceneObject o = scene_object(r, b, where, SceneObject::Kind::box, k, offsets.size());
      o.first = static_cast<uint32_t>(scene.asset.instances.size());
      add_box(scene.asset, half, glm::translate(glm::mat4(1.0f), offsets[k]) * place, material, uvs);
      o.count = 1;
      scene.objects.push_back(std::move(o));
    }
  }

}

void read_lights(Reader& r, const json& doc, LoadedScene& scene) {
  const json lights = Reader::at(doc, "lights");
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const std::string where = "lights[" + std::to_string(i) + "]";
    const json& j = lights[i];
    LocalLight l;
    const json type = Reader::at(j, "type");
    if (!type.is_string() || (type != "point" && type != "spot")) r.fail(where + ".type", "expected \"point\" or \"spot\"");
    l.type = type == "spot" ? LocalLightType::spot : LocalLightType::point;
    l.position = r.vec3(Reader::at(j, "position"), where + ".position", l.position);
    l.radius = r.number(Reader::at(j, "radius"), where + ".radius", l.radius, limits::kMinLightRadius,
                       limits::kMaxLightRadius);
    l.color = r.vec3(Reader::at(j, "color"), where + ".color", l.color);
    l.intensity = r.number(Reader::at(j, "intensity"), where + ".intensity", l.intensity,
                          limits::kMinLightIntensity, limits::kMaxLightIntensity);
    l.direction = r.vec3(Reader::at(j, "direction"), where + ".direction", l.direction);
    if (l.type == LocalLightType::spot && glm::length(l.direction) < 1e-6f) r.fail(where + ".direction", "must not be zero");
    l.outer_angle = glm::radians(r.number(Reader::at(j, "outer_degrees"), where + ".outer_degrees", 30.0f,
                                             limits::kMinSpotOuterDegrees, limits::kMaxSpotOuterDegrees));
    l.inner_angle = glm::radians(r.number(Reader::at(j, "inner_degrees"), where + ".inner_degrees", 20.0f, 0.0f,
                                          glm::degrees(l.outer_angle)));
    const json shadows = Reader::at(j, "cast_shadows");
    if (!shadows.is_null() && !shadows.is_boolean()) r.fail(where + ".cast_shadows", "expected true or false");
    l.cast_shadows = shadows.is_boolean() && shadows.get<bool>();
    const std::vector<glm::vec3> offsets = repeat_offsets(r, j, where);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      SceneObject o = scene_object(r, j, where, SceneObject::Kind::light, k, offsets.size());
      o.first = static_cast<uint32_t>(scene.lights.size());
      o.count = 1;
      scene.objects.push_back(std::move(o));
      LocalLight copy = l;
      copy.position += offsets[k];
      scene.lights.push_back(copy);
    }
  }

}

// "gltf_level": "x.gltf", or {"file": "x.gltf", "lux_per_unit": 100, "cutoff_lux": 1}: the
// glTF's node hierarchy as the level's objects (gltf_level.h); its camera when the file has none.
void read_gltf_level(Reader& r, const json& doc, const std::filesystem::path& dir, const GltfOptions& gltf_options,
                     ModelCache* cache, LoadedScene& scene) {
  const json g = Reader::at(doc, "gltf_level");
  if (g.is_null()) return;
  const json file = g.is_object() ? Reader::at(g, "file") : g;
  if (!file.is_string())
    r.fail("gltf_level", "expected a glTF path (relative to the scene file) or {\"file\", \"lux_per_unit\", \"cutoff_lux\"}");
  GltfLightUnits units;
  if (g.is_object()) {
    for (const auto& [key, value] : g.items())
      if (key != "file" && key != "lux_per_unit" && key != "cutoff_lux")
        r.fail("gltf_level." + key, "unknown key (file, lux_per_unit, cutoff_lux)");
    units.lux_per_unit = r.number(Reader::at(g, "lux_per_unit"), "gltf_level.lux_per_unit", units.lux_per_unit, 1e-6f, 1e9f);
    units.cutoff_lux = r.number(Reader::at(g, "cutoff_lux"), "gltf_level.cutoff_lux", units.cutoff_lux, 1e-9f, 1e9f);
  }
  const std::string model = (dir / file.get<std::string>()).lexically_normal().string();
  const std::shared_ptr<const SceneAsset> kept = cache ? cache->load(model, gltf_options) : nullptr;
  const SceneAsset fresh = kept ? SceneAsset{} : load_gltf(model, gltf_options);
  append_gltf_level(scene, kept ? *kept : fresh, units, !doc.contains("camera"));
}

void read_cascades(Reader& r, const json& cascades, const std::string& cw, CascadeSettings& c) {
  if (cascades.is_null()) return;
  if (!cascades.is_object()) r.fail(cw, "expected an object");
  c.count = static_cast<uint32_t>(r.number(Reader::at(cascades, "count"), cw + ".count", float(c.count), 1.0f,
                                           float(kMaxCascades)));
  c.shadow_distance =
      r.number(Reader::at(cascades, "shadow_distance"), cw + ".shadow_distance", c.shadow_distance, 1e-3f, 1e7f);
  c.split_lambda = r.number(Reader::at(cascades, "split_lambda"), cw + ".split_lambda", c.split_lambda, 0.0f, 1.0f);
  const json stabilize = Reader::at(cascades, "stabilize");
  if (!stabilize.is_null() && !stabilize.is_boolean()) r.fail(cw + ".stabilize", "expected true or false");
  if (stabilize.is_boolean()) c.stabilize = stabilize.get<bool>();
  const json splits = Reader::at(cascades, "splits");
  if (!splits.is_null()) {
    if (!splits.is_array() || splits.size() != c.count)
      r.fail(cw + ".splits", "expected an array of " + std::to_string(c.count) + " increasing distances");
    float previous = 0.0f;
    for (uint32_t k = 0; k < c.count; ++k) {
      c.splits[k] = r.number(splits[k], cw + ".splits[" + std::to_string(k) + "]", 0.0f, 1e-3f, 1e7f);
      if (c.splits[k] <= previous) r.fail(cw + ".splits", "distances must increase");
      previous = c.splits[k];
    }
  }
}

void read_suns(Reader& r, const json& doc, LoadedScene& scene) {
  const json suns = Reader::at(doc, "suns");
  for (std::size_t i = 0; i < suns.size(); ++i) {
    const std::string where = "suns[" + std::to_string(i) + "]";
    DirectionalLight s;
    s.direction = r.vec3(Reader::at(suns[i], "direction"), where + ".direction", s.direction);
    if (glm::length(s.direction) < 1e-6f) r.fail(where + ".direction", "must not be zero");
    s.direction = glm::normalize(s.direction);
    s.color = r.vec3(Reader::at(suns[i], "color"), where + ".color", s.color);
    s.intensity = r.number(Reader::at(suns[i], "intensity"), where + ".intensity", s.intensity, 0.0f, 1e6f);
    const json shadows = Reader::at(suns[i], "cast_shadows");
    if (!shadows.is_null() && !shadows.is_boolean()) r.fail(where + ".cast_shadows", "expected true or false");
    s.cast_shadows = shadows.is_boolean() && shadows.get<bool>();
    read_cascades(r, Reader::at(suns[i], "cascades"), where + ".cascades", s.cascades);
    scene.suns.push_back(s);
  }

}

void read_sky(Reader& r, const json& doc, LoadedScene& scene) {
  const json sky = Reader::at(doc, "sky");
  if (!sky.is_null()) {
    if (!sky.is_object()) r.fail("sky", "expected an object");
    scene.sky.enabled = true;
    scene.sky.zenith = r.vec3(Reader::at(sky, "zenith"), "sky.zenith", scene.sky.zenith);
    scene.sky.horizon = r.vec3(Reader::at(sky, "horizon"), "sky.horizon", scene.sky.horizon);
    scene.sky.ground = r.vec3(Reader::at(sky, "ground"), "sky.ground", scene.sky.ground);
    scene.sky.sun_disc = glm::radians(r.number(Reader::at(sky, "sun_disc_degrees"), "sky.sun_disc_degrees",
                                               glm::degrees(scene.sky.sun_disc), 0.0f, 20.0f));
  }
}

void read_grade(Reader& r, const json& j, const std::string& where, ColorGrade& g) {
  if (j.is_null()) return;
  if (!j.is_object()) r.fail(where, "expected an object");
  g.shadows = r.vec3(Reader::at(j, "shadows"), where + ".shadows", g.shadows);
  g.midtones = r.vec3(Reader::at(j, "midtones"), where + ".midtones", g.midtones);
  g.highlights = r.vec3(Reader::at(j, "highlights"), where + ".highlights", g.highlights);
  g.contrast = r.number(Reader::at(j, "contrast"), where + ".contrast", g.contrast, 0.0f, 4.0f);
  g.brightness = r.number(Reader::at(j, "brightness"), where + ".brightness", g.brightness, -1.0f, 1.0f);
}

bool flag(const Reader& r, const json& j, const std::string& where, bool fallback) {
  if (j.is_null()) return fallback;
  if (!j.is_boolean()) r.fail(where, "expected true or false");
  return j.get<bool>();
}

// "post": post-processing (post.h). An effect's object present means it is on unless
// "enabled": false says otherwise.
void read_post(Reader& r, const json& doc, LoadedScene& scene) {
  const json post = Reader::at(doc, "post");
  if (post.is_null()) return;
  if (!post.is_object()) r.fail("post", "expected an object");
  PostProcess& p = scene.post;
  p.exposure = r.number(Reader::at(post, "exposure"), "post.exposure", p.exposure, 0.0f, 1e4f);
  const json tone = Reader::at(post, "tone");
  if (!tone.is_null()) {
    if (!tone.is_string()) r.fail("post.tone", "expected \"clamp\", \"reinhard\" or \"aces\"");
    p.tone = parse_tone_curve(tone.get<std::string>(), "scene '" + r.file + "': post.tone");
  }
  p.white = r.number(Reader::at(post, "white"), "post.white", p.white, 0.01f, 1e4f);
  if (const json b = Reader::at(post, "bloom"); !b.is_null()) {
    if (!b.is_object()) r.fail("post.bloom", "expected an object");
    p.bloom.enabled = flag(r, Reader::at(b, "enabled"), "post.bloom.enabled", true);
    p.bloom.threshold = r.number(Reader::at(b, "threshold"), "post.bloom.threshold", p.bloom.threshold, 0.0f, 1e4f);
    p.bloom.knee = r.number(Reader::at(b, "knee"), "post.bloom.knee", p.bloom.knee, 0.0f, 1e4f);
    p.bloom.intensity = r.number(Reader::at(b, "intensity"), "post.bloom.intensity", p.bloom.intensity, 0.0f, 100.0f);
    p.bloom.levels = static_cast<uint32_t>(
        r.number(Reader::at(b, "levels"), "post.bloom.levels", float(p.bloom.levels), 1.0f, float(kMaxBloomLevels)));
  }
  if (const json c = Reader::at(post, "color"); !c.is_null()) {
    if (!c.is_object()) r.fail("post.color", "expected an object");
    ColorCorrection& cc = p.color;
    cc.enabled = flag(r, Reader::at(c, "enabled"), "post.color.enabled", true);
    read_grade(r, Reader::at(c, "near"), "post.color.near", cc.near_grade);
    cc.far_grade = cc.near_grade;  // one set given: the same at every depth
    read_grade(r, Reader::at(c, "far"), "post.color.far", cc.far_grade);
    cc.near_depth = r.number(Reader::at(c, "near_depth"), "post.color.near_depth", cc.near_depth, 0.0f, 1e6f);
    cc.far_depth = r.number(Reader::at(c, "far_depth"), "post.color.far_depth", cc.far_depth, 0.0f, 1e6f);
    if (cc.far_depth <= cc.near_depth) r.fail("post.color.far_depth", "must be greater than near_depth");
    cc.lut_size = static_cast<uint32_t>(r.number(Reader::at(c, "lut_size"), "post.color.lut_size", float(cc.lut_size),
                                                 float(kMinLutSize), float(kMaxLutSize)));
  }
  if (const json g = Reader::at(post, "grain"); !g.is_null()) {
    if (!g.is_object()) r.fail("post.grain", "expected an object");
    p.grain.enabled = flag(r, Reader::at(g, "enabled"), "post.grain.enabled", true);
    p.grain.intensity = r.number(Reader::at(g, "intensity"), "post.grain.intensity", p.grain.intensity, 0.0f, 0.5f);
  }
  if (const json m = Reader::at(post, "motion_blur"); !m.is_null()) {
    if (!m.is_object()) r.fail("post.motion_blur", "expected an object");
    p.motion_blur.enabled = flag(r, Reader::at(m, "enabled"), "post.motion_blur.enabled", true);
    p.motion_blur.shutter =
        r.number(Reader::at(m, "shutter"), "post.motion_blur.shutter", p.motion_blur.shutter, 0.0f, 4.0f);
    p.motion_blur.threshold_px =
        r.number(Reader::at(m, "threshold_px"), "post.motion_blur.threshold_px", p.motion_blur.threshold_px, 0.0f, 1e4f);
  }
  if (const json d = Reader::at(post, "dof"); !d.is_null()) {
    if (!d.is_object()) r.fail("post.dof", "expected an object");
    DepthOfField& f = p.dof;
    f.enabled = flag(r, Reader::at(d, "enabled"), "post.dof.enabled", true);
    f.focus_distance = r.number(Reader::at(d, "focus_distance"), "post.dof.focus_distance", f.focus_distance, 0.0f, 1e6f);
    f.focus_range = r.number(Reader::at(d, "focus_range"), "post.dof.focus_range", f.focus_range, 0.0f, 1e6f);
    f.transition = r.number(Reader::at(d, "transition"), "post.dof.transition", f.transition, 0.01f, 1e6f);
    f.max_radius_px = r.number(Reader::at(d, "max_radius_px"), "post.dof.max_radius_px", f.max_radius_px, 1.0f, 32.0f);
  }
  if (const json l = Reader::at(post, "lens"); !l.is_null()) {
    if (!l.is_object()) r.fail("post.lens", "expected an object");
    LensReflections& f = p.lens;
    f.enabled = flag(r, Reader::at(l, "enabled"), "post.lens.enabled", true);
    f.intensity = r.number(Reader::at(l, "intensity"), "post.lens.intensity", f.intensity, 0.0f, 10.0f);
    f.ghosts = static_cast<uint32_t>(r.number(Reader::at(l, "ghosts"), "post.lens.ghosts", float(f.ghosts), 1.0f, 8.0f));
    f.ghost_spacing = r.number(Reader::at(l, "ghost_spacing"), "post.lens.ghost_spacing", f.ghost_spacing, 0.0f, 1.0f);
    f.halo_radius = r.number(Reader::at(l, "halo_radius"), "post.lens.halo_radius", f.halo_radius, 0.0f, 1.0f);
    f.halo_intensity =
        r.number(Reader::at(l, "halo_intensity"), "post.lens.halo_intensity", f.halo_intensity, 0.0f, 10.0f);
  }
  validate_post(p, "scene '" + r.file + "'");  // the ranges of the curves' colours
}

}  // namespace

LoadedScene load_scene_file(const std::string& path, const GltfOptions& gltf_options, ModelCache* cache) {
  Reader r{path};
  std::ifstream in(path);
  if (!in) throw Error("scene '" + path + "' does not exist or cannot be read");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // a syntax error, or a number beyond a double (out_of_range)
    throw Error("scene '" + path + "' is not valid JSON: " + e.what());
  }
  if (!doc.is_object()) r.fail("(top level)", "expected an object");
  for (const char* list : {"models", "boxes", "lights", "suns"})
    if (doc.contains(list) && !doc[list].is_array()) r.fail(list, "expected an array");

  LoadedScene scene;
  scene.source = path;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();

  read_camera(r, doc, scene);
  read_models(r, doc, dir, gltf_options, cache, scene);
  read_boxes(r, doc, dir, scene);
  read_lights(r, doc, scene);
  read_suns(r, doc, scene);
  read_gltf_level(r, doc, dir, gltf_options, cache, scene);
  read_sky(r, doc, scene);
  read_post(r, doc, scene);
  return scene;
}

FrameDescription frame_for_scene(const LoadedScene& scene, float aspect) {
  FrameDescription f;
  const glm::mat4 camera_world = glm::inverse(glm::lookAt(scene.camera.position, scene.camera.target,
                                                          std::abs(glm::normalize(scene.camera.target - scene.camera.position).y) > 0.99f
                                                              ? glm::vec3(0, 0, 1)
                                                              : glm::vec3(0, 1, 0)));
  f.view = make_view(camera_world, scene.camera.yfov, aspect, scene.camera.znear, scene.camera.zfar);
  append_asset_draws(scene.asset, glm::mat4(1.0f), f.opaque);
  f.lights = scene.lights;
  f.suns = scene.suns;
  f.ambient = scene.ambient;
  f.background = scene.background;
  f.sky = scene.sky;
  f.post = scene.post;
  move_transparents(f, scene.asset);
  if (f.post.color.enabled) bake_color_luts(f.post.color);
  return f;
}

}  // namespace halogen::render
