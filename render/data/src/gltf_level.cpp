// See gltf_level.h. Called by load_scene_file() for a scene file's "gltf_level".
#include "halogen/render/gltf_level.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "halogen/render/error.h"

namespace halogen::render {
namespace {

glm::vec3 down_minus_z(const glm::mat4& world) {
  const glm::vec3 d = -glm::vec3(world[2]);
  return glm::length(d) > 1e-12f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
}

std::string node_origin(const SceneAsset& gltf, const SceneNodeAsset& n) {
  return "glTF '" + gltf.source + "' node " + std::to_string(n.gltf_node) + (n.name.empty() ? "" : " '" + n.name + "'");
}

// A light node's extras "cast_shadows" (absent: false).
bool cast_shadows(const std::string& extras, const std::string& origin) {
  if (extras.empty()) return false;
  const nlohmann::json j = nlohmann::json::parse(extras, nullptr, false);
  if (!j.is_object() || !j.contains("cast_shadows")) return false;
  if (!j["cast_shadows"].is_boolean()) throw Error(origin + ": extras.cast_shadows: expected true or false");
  return j["cast_shadows"].get<bool>();
}

}  // namespace

LocalLight local_light_from_gltf(const LightAsset& light, const GltfLightUnits& units, std::vector<std::string>& warnings) {
  LocalLight l;
  const std::string label = "light '" + light.name + "'";
  l.type = light.type == LightType::spot ? LocalLightType::spot : LocalLightType::point;
  l.position = glm::vec3(light.world[3]);
  l.direction = down_minus_z(light.world);
  l.color = light.color;
  const float intensity = light.intensity / units.lux_per_unit;
  l.intensity = std::clamp(intensity, limits::kMinLightIntensity, limits::kMaxLightIntensity);
  if (l.intensity != intensity) warnings.push_back(label + ": intensity clamped to the engine's limit");
  const float radius = light.range > 0.0f ? light.range : std::sqrt(std::max(light.intensity, 0.0f) / units.cutoff_lux);
  l.radius = std::clamp(radius, limits::kMinLightRadius, limits::kMaxLightRadius);
  if (l.radius != radius && light.range > 0.0f) warnings.push_back(label + ": range clamped to the engine's limit");
  const float max_outer = glm::radians(limits::kMaxSpotOuterDegrees), min_outer = glm::radians(limits::kMinSpotOuterDegrees);
  l.outer_angle = std::clamp(light.outer_cone, min_outer, max_outer);
  if (l.type == LocalLightType::spot && l.outer_angle != light.outer_cone)
    warnings.push_back(label + ": outerConeAngle clamped to the engine's " +
                       std::to_string(int(limits::kMaxSpotOuterDegrees)) + " degrees");
  l.inner_angle = std::clamp(light.inner_cone, 0.0f, l.outer_angle);
  return l;
}

DirectionalLight sun_from_gltf(const LightAsset& light, const GltfLightUnits& units) {
  DirectionalLight s;
  s.direction = down_minus_z(light.world);
  s.color = light.color;
  s.intensity = std::clamp(light.intensity / units.lux_per_unit, 0.0f, 1e6f);
  return s;
}

void append_gltf_level(LoadedScene& scene, const SceneAsset& gltf, const GltfLightUnits& units, bool use_camera) {
  const auto instance_base = static_cast<uint32_t>(scene.asset.instances.size());
  append_asset(scene.asset, gltf, glm::mat4(1.0f));
  scene.gltf_level = gltf.source;
  scene.gltf_level_extras = gltf.scene_extras;
  std::vector<int32_t> object_of(gltf.scene_nodes.size(), -1);
  for (std::size_t i = 0; i < gltf.scene_nodes.size(); ++i) {
    const SceneNodeAsset& n = gltf.scene_nodes[i];
    SceneObject o;
    o.name = n.name;
    o.extras = n.extras;
    o.parent = n.parent >= 0 ? object_of.at(static_cast<std::size_t>(n.parent)) : -1;
    o.world = n.world;
    o.origin = node_origin(gltf, n);
    const LightAsset* light = n.light >= 0 ? &gltf.lights.at(static_cast<std::size_t>(n.light)) : nullptr;
    const bool local_light = light && light->type != LightType::directional;
    const bool shadows = light ? cast_shadows(n.extras, o.origin) : false;
    auto add_light = [&](SceneObject& lo) {
      lo.kind = SceneObject::Kind::light;
      lo.first = static_cast<uint32_t>(scene.lights.size());
      lo.count = 1;
      LocalLight l = local_light_from_gltf(*light, units, scene.asset.warnings);
      l.cast_shadows = shadows;
      scene.lights.push_back(l);
    };
    if (n.instance >= 0) {
      o.kind = SceneObject::Kind::model;
      o.first = instance_base + static_cast<uint32_t>(n.instance);
      o.count = 1;
    } else if (local_light) {
      add_light(o);
    } else {
      o.kind = SceneObject::Kind::node;
    }
    object_of[i] = static_cast<int32_t>(scene.objects.size());
    scene.objects.push_back(o);
    if (n.instance >= 0 && local_light) {  // the light hangs under the mesh it sits in
      SceneObject lo;
      lo.name = n.name;
      lo.parent = object_of[i];
      lo.world = n.world;
      lo.origin = o.origin + " (its light)";
      add_light(lo);
      scene.objects.push_back(lo);
    }
    if (light && !local_light) {
      DirectionalLight sun = sun_from_gltf(*light, units);
      sun.cast_shadows = shadows;
      scene.suns.push_back(sun);
    }
  }
  if (use_camera && !gltf.cameras.empty()) {
    const CameraAsset& c = gltf.cameras.front();
    scene.camera.position = glm::vec3(c.world[3]);
    scene.camera.target = scene.camera.position + down_minus_z(c.world);
    scene.camera.yfov = c.yfov;
    scene.camera.znear = c.znear;
    scene.camera.zfar = c.zfar;
  }
}

}  // namespace halogen::render
