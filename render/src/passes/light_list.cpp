// See light_list.h.
#include "passes/light_list.h"

#include <algorithm>
#include <limits>

#include "halogen/render/log.h"

namespace halogen::render {

glm::vec4 LightList::weapon_sphere(const FrameDescription& frame, const GpuScene& scene, uint32_t w, uint32_t h) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  glm::vec2 screen_lo(1.0f), screen_hi(-1.0f);
  bool behind = false;
  const glm::mat4 weapon_view_proj = frame.view.weapon_proj * frame.view.view;
  for (const DrawPart& part : frame.weapon) {
    const Bounds& b = scene.primitives()[part.primitive].bounds;  // validated
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
      const glm::vec4 p = part.world * glm::vec4(corner, 1.0f);
      lo = glm::min(lo, glm::vec3(p));
      hi = glm::max(hi, glm::vec3(p));
      const glm::vec4 clip = weapon_view_proj * p;
      behind = behind || clip.w <= 1e-6f;
      if (clip.w > 1e-6f) {
        screen_lo = glm::min(screen_lo, glm::vec2(clip) / clip.w);
        screen_hi = glm::max(screen_hi, glm::vec2(clip) / clip.w);
      }
    }
  }
  weapon_scissor = {{0, 0}, {w, h}};
  if (frame.weapon.empty()) return glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
  if (!behind) {
    const auto x0 = std::clamp(int32_t(std::floor((screen_lo.x * 0.5f + 0.5f) * float(w))) - 1, 0, int32_t(w));
    const auto y0 = std::clamp(int32_t(std::floor((screen_lo.y * 0.5f + 0.5f) * float(h))) - 1, 0, int32_t(h));
    const auto x1 = std::clamp(int32_t(std::ceil((screen_hi.x * 0.5f + 0.5f) * float(w))) + 1, x0, int32_t(w));
    const auto y1 = std::clamp(int32_t(std::ceil((screen_hi.y * 0.5f + 0.5f) * float(h))) + 1, y0, int32_t(h));
    weapon_scissor = {{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
  }
  return glm::vec4(0.5f * (lo + hi), 0.5f * glm::length(hi - lo));
}

void LightList::prepare(Core& core, bool shadow_maps, bool volumes) {
  const FrameDescription& frame = *core.frame.desc;
  const bool reference = core.reference;
  std::vector<LightDraw>& light_draws = core.frame.lights;
  unshadowed = 0;
  light_draws.clear();
  weapon_index.assign(frame.lights.size(), -1);
  weapon_draws.clear();
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  const glm::mat4 weapon_view_proj = frame.view.weapon_proj * frame.view.view;
  const glm::mat4 camera_world = glm::inverse(frame.view.view);
  const glm::vec3 eye = glm::vec3(camera_world[3]);
  // The near plane from the standard projection (the reversed one's depth terms differ).
  const float near_margin = near_plane_corner_distance(core.reversed_z ? reversed_z_projection(frame.view.proj) : frame.view.proj);
  const glm::vec4 weapon = volumes ? weapon_sphere(frame, *core.frame.scene, core.frame.w, core.frame.h) : glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
  non_finite = 0;
  for (std::size_t index = 0; index < frame.lights.size(); ++index) {
    // A light with a NaN or infinite field (a bad source upstream) is drawn as nothing: a
    // dark speck behind the eye, so the frame's light indices stay as they are.
    LocalLight light = frame.lights[index];
    if (!is_finite(light)) {
      if (non_finite++ == 0 && !warned_non_finite_) {
        HALOGEN_LOG_WARN("frame description: light %zu has a non-finite position, radius, colour, intensity or "
                         "angle; such lights are not drawn (warned once)",
                         index);
        warned_non_finite_ = true;
      }
      light = LocalLight{};
      light.position = eye + 10.0f * glm::vec3(camera_world[2]);  // behind the camera
      light.radius = 1e-3f;
      light.intensity = 0.0f;
    }
    const LightVolume v = light_volume(light, eye, near_margin);
    LightDraw ld;
    // The reference skips nothing: every light is stencil-marked (unless the camera is inside).
    const bool marked = v.marked || reference;
    ld.mode = v.camera_inside ? VolumeMode::inside : marked ? VolumeMode::marked : VolumeMode::unmarked;
    ld.cone = v.cone;
    ld.push.volume_to_clip = view_proj * v.world;
    ld.push.position_radius = glm::vec4(glm::vec3(frame.view.view * glm::vec4(light.position, 1.0f)),
                                        std::max(light.radius, 1e-4f));
    ld.push.color = glm::vec4(light.color * light.intensity, 0.0f);
    const bool spot = light.type == LocalLightType::spot;
    const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
    const float outer = std::clamp(light.outer_angle, 0.0f, 3.14159f);
    ld.push.direction_cos_outer = glm::vec4(glm::normalize(glm::mat3(frame.view.view) * dir), std::cos(outer));
    // Shadows: lights with a shadow list that holds a caster, at a size where the shadow has
    // not faded out. A list without casters would render an empty map that shadows nothing:
    // the light is shaded unshadowed instead, the same image without the pass.
    // The reference shadows every casting light at full strength, whatever its size on screen.
    // Extraction's fade when it set one (light.shadow_strength), else computed here.
    ld.shadow_strength = reference ? shadow_strength(light, std::numeric_limits<float>::infinity())
                         : light.shadow_strength >= 0.0f ? std::min(light.shadow_strength, 1.0f)
                                                         : shadow_strength(light, v.angular_size);
    if (ld.shadow_strength > 0.0f && light.shadow_list >= 0 &&
        light.shadow_list < static_cast<int32_t>(frame.shadow_lists.size()) &&
        !frame.shadow_lists[light.shadow_list].parts.empty()) {
      if (shadow_maps)
        ld.shadow = light.shadow_list;
      else
        unshadowed += 1;
    }
    // Volumes shade the world's depth range; full-screen passes shade every pixel.
    ld.push.params = glm::vec4(std::cos(std::clamp(light.inner_angle, 0.0f, outer)), spot ? 1.0f : 0.0f,
                               ld.shadow >= 0 ? float(ld.shadow) : -1.0f, volumes ? 0.0f : 2.0f);
    // A light that reaches the weapon shades it again: the volume in the weapon's projection
    // and depth range, by its back faces with depth GREATER (the camera may be inside it).
    // Every world pixel lies beyond the weapon range, so it fails the test and costs no
    // shading (front faces with LESS_EQUAL would pass on all of them); no stencil marking.
    if (weapon.w >= 0.0f && glm::length(light.position - glm::vec3(weapon)) < light.radius + weapon.w) {
      LightDraw wd = ld;
      wd.mode = VolumeMode::inside;
      wd.push.volume_to_clip = weapon_view_proj * v.world;
      wd.push.params.w = 1.0f;
      weapon_index[light_draws.size()] = static_cast<int32_t>(weapon_draws.size());
      weapon_draws.push_back(wd);
    }
    light_draws.push_back(ld);
  }
}

}  // namespace halogen::render
