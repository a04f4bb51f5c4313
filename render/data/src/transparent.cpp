// See transparent.h.
#include "halogen/render/transparent.h"

#include <algorithm>
#include <cmath>

#include "halogen/render/culling.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::render {

float light_contribution(const LocalLight& light, const Bounds& world) {
  const float radius = std::max(light.radius, limits::kMinLightRadius);
  const glm::vec3 nearest = glm::clamp(light.position, world.min, world.max);
  const float attenuation = encoding::light_attenuation(glm::length(nearest - light.position), radius);
  if (!(attenuation > 0.0f)) return 0.0f;  // NaN too
  float cone = 1.0f;
  if (light.type == LocalLightType::spot) {
    const glm::vec3 centre = 0.5f * (world.min + world.max);
    const float sphere = 0.5f * glm::length(world.max - world.min);
    const glm::vec3 to = centre - light.position;
    const float distance = glm::length(to);
    if (distance > sphere) {
      // The widest angle off the spot's axis at which the sphere is seen, against its cone.
      const float off_axis = std::acos(std::clamp(glm::dot(to / distance, glm::normalize(light.direction)), -1.0f, 1.0f));
      const float nearest_angle = std::max(0.0f, off_axis - std::asin(std::min(1.0f, sphere / distance)));
      cone = encoding::spot_falloff(std::cos(nearest_angle), std::cos(light.outer_angle), std::cos(light.inner_angle));
    }
  }
  const float c = light.intensity * encoding::luminance(light.color) * attenuation * cone;
  return std::isfinite(c) && c > 0.0f ? c : 0.0f;
}

std::array<uint32_t, kTransparentLights> pick_transparent_lights(std::span<const LocalLight> lights,
                                                                 const Bounds& world) {
  std::array<uint32_t, kTransparentLights> pick;
  std::array<float, kTransparentLights> score;
  pick.fill(kNoLight);
  score.fill(0.0f);
  for (uint32_t i = 0; i < lights.size(); ++i) {
    const float c = light_contribution(lights[i], world);
    if (c <= 0.0f) continue;
    // Insert after every pick at least as large (earlier indices win ties).
    uint32_t k = kTransparentLights;
    while (k > 0 && (pick[k - 1] == kNoLight || score[k - 1] < c)) --k;
    if (k == kTransparentLights) continue;
    for (uint32_t j = kTransparentLights - 1; j > k; --j) {
      pick[j] = pick[j - 1];
      score[j] = score[j - 1];
    }
    pick[k] = i;
    score[k] = c;
  }
  return pick;
}

void sort_back_to_front(std::vector<TransparentPart>& parts) {
  std::stable_sort(parts.begin(), parts.end(),
                   [](const TransparentPart& a, const TransparentPart& b) { return a.view_depth > b.view_depth; });
}

void move_transparents(FrameDescription& frame, const SceneAsset& asset) {
  std::vector<Bounds> primitive_bounds;
  for (const MeshAsset& m : asset.meshes)
    for (const PrimitiveAsset& p : m.primitives) primitive_bounds.push_back(p.bounds);
  std::size_t kept = 0;
  for (const DrawPart& part : frame.opaque) {
    if (!(part.flags & kDrawTransparent) || part.primitive >= primitive_bounds.size()) {
      frame.opaque[kept++] = part;
      continue;
    }
    TransparentPart t;
    t.part = part;
    const Bounds world = transform_bounds(primitive_bounds[part.primitive], part.world);
    t.lights = pick_transparent_lights(frame.lights, world);
    t.view_depth = -(frame.view.view * glm::vec4(0.5f * (world.min + world.max), 1.0f)).z;
    frame.transparent.push_back(t);
  }
  frame.opaque.resize(kept);
  sort_back_to_front(frame.transparent);
}

}  // namespace halogen::render
