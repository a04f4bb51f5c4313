// Internal to bake/: the frame's lights as the shaders receive them (prepare_lights' clamps,
// non-finite lights dropped) and the light each one brings to a point with exact visibility,
// shared by the ground truth (Phong at camera hits) and the probe baker (diffuse at path
// vertices, deltas at the probe). The sky's gradient is here too (sky.frag), and the path
// tracer the probes and lightmaps share.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/probes.h"
#include "halogen/bake/tiles.h"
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
  // times attenuation times visibility (a sun's visibility min'd with `sun_occlusion`); the
  // visibility is the shadow ray's transmittance: 0 or 1, or what transparent surfaces let
  // through. Shadow
  // rays leave from `origin` (p pushed off its surface). With `n` non-zero, lights behind it
  // are skipped without a ray (they add nothing to a surface facing n).
  template <class Fn>
  void gather(const TraceScene& scene, const glm::vec3& p, const glm::vec3& origin, const glm::vec3& n, float sun_occlusion,
              uint64_t& rays, Fn&& fn) const {
    const bool surface = n != glm::vec3(0.0f);
    for (const Sun& sun : suns_) {
      if (surface && glm::dot(n, sun.to_light) <= 0.0f) continue;
      glm::vec3 v(1.0f);
      if (sun.shadowed) {
        rays += 1;
        v = scene.transmittance({origin, sun.to_light});
      }
      v = glm::min(v, glm::vec3(sun_occlusion));
      if (std::max({v.r, v.g, v.b}) > 0.0f) fn(sun.to_light, sun.color * v);
    }
    for (const Light& l : lights_) {
      const glm::vec3 to_light = l.position - p;
      const float distance = glm::length(to_light);
      const glm::vec3 dir = to_light / std::max(distance, 1e-6f);
      float attenuation = encoding::light_attenuation(distance, l.radius);
      if (l.spot) attenuation *= encoding::spot_falloff(glm::dot(-dir, l.direction), l.cos_outer, l.cos_inner);
      if (attenuation <= 0.0f || (surface && glm::dot(n, dir) <= 0.0f)) continue;
      glm::vec3 v(1.0f);
      if (l.shadowed) {
        rays += 1;
        v = scene.transmittance({origin, l.position - origin, 0.0f, 1.0f});
        if (std::max({v.r, v.g, v.b}) <= 0.0f) continue;
      }
      fn(dir, l.color * attenuation * v);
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

constexpr float kPi = std::numbers::pi_v<float>;

// Builds a frame around n and returns a cosine-distributed direction from (u1, u2).
inline glm::vec3 cosine_direction(const glm::vec3& n, float u1, float u2) {
  const glm::vec3 t = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
  const glm::vec3 b = glm::cross(n, t);
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0f, 1.0f - u1)) * n);
}

// The probes' and lightmaps' estimator (probes.h describes it). Paths go on through
// transparent surfaces (at most kMaxPanes), attenuated by their transmission.
constexpr uint32_t kMaxPanes = 16;
struct PathTracer {
  const TraceScene& scene;
  const StaticLights& statics;
  DirectLights lights;

  PathTracer(const TraceScene& s, const StaticLights& l)
      : scene(s), statics(l), lights(l.lights, l.suns, [](const auto&) { return true; }) {}

  glm::vec3 escaped(const glm::vec3& d) const {
    return statics.sky.enabled ? sky_radiance(statics.sky, d, nullptr) : statics.background;
  }

  // Radiance arriving at `origin` from unit direction `d`.
  glm::vec3 radiance(glm::vec3 origin, glm::vec3 d, uint32_t bounces, uint32_t& rng, uint64_t& rays) const {
    glm::vec3 sum(0.0f), throughput(1.0f);
    uint32_t passes = 0;  // transparent surfaces crossed
    for (uint32_t depth = 0;; ++depth) {
      rays += 1;
      const std::optional<TraceHit> hit = scene.intersect({origin, d}, false);
      if (!hit) return sum + throughput * escaped(d);
      const HitPoint hp = scene.hit_point(*hit, d);
      if (scene.transparent(hit->part) && passes < kMaxPanes) {
        // Through a transparent surface, attenuated, without a bounce (what the shadow rays'
        // transmittance does); its own reflection is left out.
        ++passes;
        throughput *= scene.transmission(*hit, d);
        if (std::max({throughput.r, throughput.g, throughput.b}) <= 0.0f) return sum;
        origin = TraceScene::offset_origin(hp.position, -hp.geometric_normal);
        --depth;  // the loop's ++depth: crossing is no bounce
        continue;
      }
      const Surface s = evaluate_surface(scene.asset(), *hp.material, hp.inputs);
      const glm::vec3 out = TraceScene::offset_origin(hp.position, hp.geometric_normal);
      glm::vec3 direct(0.0f);
      lights.gather(scene, hp.position, out, s.normal, 1.0f, rays,
                    [&](const glm::vec3& l, const glm::vec3& e) { direct += e * std::max(glm::dot(s.normal, l), 0.0f); });
      sum += throughput * (s.emissive + s.albedo * direct);
      if (depth >= bounces) return sum;
      throughput *= s.albedo;
      if (std::max({throughput.r, throughput.g, throughput.b}) <= 0.0f) return sum;
      // The bounce leaves on the side the ray arrived from, around the geometric side's normal.
      glm::vec3 n = s.normal;
      if (glm::dot(n, hp.geometric_normal) < 0.0f) n = hp.geometric_normal;
      const float u1 = next_uniform(rng), u2 = next_uniform(rng);
      origin = out;
      d = cosine_direction(n, u1, u2);
    }
  }

  // The lights seen from a point in free space, each as a delta of its colour.
  template <class Fn>
  void deltas(const glm::vec3& p, uint64_t& rays, Fn&& fn) const {
    lights.gather(scene, p, p, glm::vec3(0.0f), 1.0f, rays, fn);
  }
};

}  // namespace halogen::bake::detail
