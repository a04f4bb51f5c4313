// Internal to bake/: the frame's lights as the shaders receive them (prepare_lights' clamps,
// non-finite lights dropped) and the light each one brings to a point with exact visibility,
// shared by the ground truth (Phong at camera hits) and the probe baker (diffuse at path
// vertices, deltas at the probe). The sky's gradient is here too (sky.frag).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/trace_scene.h"
#include "halogen/render/frame.h"
#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::bake::detail {

inline bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

class DirectLights {
 public:
  // `shadowed(i, sun)`: whether light i (or sun i) gets shadow rays.
  template <class Shadowed>
  DirectLights(const std::vector<render::LocalLight>& lights, const std::vector<render::DirectionalLight>& suns,
               Shadowed&& shadowed) {
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const render::LocalLight& l = lights[i];
      if (!finite(l.position) || !finite(l.color) || !finite(l.direction) || !std::isfinite(l.radius) ||
          !std::isfinite(l.intensity) || !std::isfinite(l.inner_angle) || !std::isfinite(l.outer_angle))
        continue;  // the renderer draws such a light as nothing
      Light out;
      out.position = l.position;
      out.radius = std::max(l.radius, 1e-4f);
      out.color = l.color * l.intensity;
      out.spot = l.type == render::LocalLightType::spot;
      out.direction = glm::length(l.direction) > 1e-6f ? glm::normalize(l.direction) : glm::vec3(0, -1, 0);
      const float outer = std::clamp(l.outer_angle, 0.0f, 3.14159f);
      out.cos_outer = std::cos(outer);
      out.cos_inner = std::cos(std::clamp(l.inner_angle, 0.0f, outer));
      out.shadowed = shadowed(l);
      lights_.push_back(out);
    }
    for (const render::DirectionalLight& s : suns) {
      if (!finite(s.direction) || !finite(s.color) || !std::isfinite(s.intensity) || !(glm::length(s.direction) > 0.0f)) continue;
      suns_.push_back({-glm::normalize(s.direction), s.color * s.intensity, shadowed(s)});
    }
  }

  // Calls fn(l, e) for every light that reaches `p`: l the unit vector towards it, e its colour
  // times attenuation times visibility (a sun's visibility min'd with `sun_occlusion`). Shadow
  // rays leave from `origin` (p pushed off its surface). With `n` non-zero, lights behind it
  // are skipped without a ray (they add nothing to a surface facing n).
  template <class Fn>
  void gather(const TraceScene& scene, const glm::vec3& p, const glm::vec3& origin, const glm::vec3& n, float sun_occlusion,
              uint64_t& rays, Fn&& fn) const {
    const bool surface = n != glm::vec3(0.0f);
    for (const Sun& sun : suns_) {
      if (surface && glm::dot(n, sun.to_light) <= 0.0f) continue;
      float v = 1.0f;
      if (sun.shadowed) {
        rays += 1;
        v = scene.occluded({origin, sun.to_light}) ? 0.0f : 1.0f;
      }
      v = std::min(v, sun_occlusion);
      if (v > 0.0f) fn(sun.to_light, sun.color * v);
    }
    for (const Light& l : lights_) {
      const glm::vec3 to_light = l.position - p;
      const float distance = glm::length(to_light);
      const glm::vec3 dir = to_light / std::max(distance, 1e-6f);
      float attenuation = encoding::light_attenuation(distance, l.radius);
      if (l.spot) attenuation *= encoding::spot_falloff(glm::dot(-dir, l.direction), l.cos_outer, l.cos_inner);
      if (attenuation <= 0.0f || (surface && glm::dot(n, dir) <= 0.0f)) continue;
      if (l.shadowed) {
        rays += 1;
        if (scene.occluded({origin, l.position - origin, 0.0f, 1.0f})) continue;
      }
      fn(dir, l.color * attenuation);
    }
  }

 private:
  struct Light {
    glm::vec3 position{0.0f};
    float radius = 1.0f;
    glm::vec3 color{0.0f};
    bool spot = false;
    glm::vec3 direction{0.0f, -1.0f, 0.0f};
    float cos_outer = -1.0f, cos_inner = 1.0f;
    bool shadowed = false;
  };
  struct Sun {
    glm::vec3 to_light{0.0f, 1.0f, 0.0f};
    glm::vec3 color{0.0f};
    bool shadowed = false;
  };
  std::vector<Light> lights_;
  std::vector<Sun> suns_;
};

// sky.frag's gradient in world direction `d` (unit), and with `suns` non-empty the first sun's
// disc (`sun_disc` radians) on it.
inline glm::vec3 sky_radiance(const render::Sky& sky, const glm::vec3& d, const std::vector<render::DirectionalLight>* suns) {
  const float up = d.y;
  glm::vec3 c = up >= 0.0f ? glm::mix(sky.horizon, sky.zenith, std::sqrt(up)) : glm::mix(sky.horizon, sky.ground, std::sqrt(-up));
  if (suns && !suns->empty() && sky.sun_disc > 0.0f) {
    const render::DirectionalLight& sun = suns->front();
    const float edge = std::cos(sky.sun_disc);
    const float cos_sun = glm::dot(d, -glm::normalize(sun.direction));
    c += sun.color * sun.intensity * glm::smoothstep(edge - 0.0005f, edge + 0.0005f, cos_sun);
  }
  return c;
}

}  // namespace halogen::bake::detail
