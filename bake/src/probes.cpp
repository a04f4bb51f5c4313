// See probes.h.
#include "halogen/bake/probes.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include "direct_light.h"
#include "halogen/bake/error.h"
#include "halogen/bake/tiles.h"

namespace halogen::bake {
namespace {

using detail::cosine_direction;
using detail::kPi;
using Tracer = detail::PathTracer;

glm::vec3 sphere_direction(float u, float v) {
  const float z = 1.0f - 2.0f * u, r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * v;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr uint32_t kBlock = 64;  // sphere samples per job item

}  // namespace

uint64_t probe_work_items(std::size_t probes, const ProbeBakeSettings& settings) {
  const auto k = static_cast<uint64_t>(std::ceil(std::sqrt(double(settings.samples))));
  return uint64_t(probes) * ((k * k + kBlock - 1) / kBlock);
}

ProbeBake bake_probes(jobs::JobScheduler& jobs, const TraceScene& scene, const StaticLights& statics,
                      std::span<const glm::vec3> positions, const ProbeBakeSettings& settings, const RunControl& control) {
  if (settings.samples == 0 || settings.samples > (1u << 24))
    throw Error("probe bake: samples " + std::to_string(settings.samples) + " is outside 1..16777216");
  if (settings.bounces > 64) throw Error("probe bake: bounces " + std::to_string(settings.bounces) + " is above 64");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!detail::finite(positions[i])) throw Error("probe bake: probe " + std::to_string(i) + " has a non-finite position");
  const auto start = std::chrono::steady_clock::now();
  const Tracer tracer(scene, statics);
  const auto k = static_cast<uint32_t>(std::ceil(std::sqrt(double(settings.samples))));
  const uint32_t samples = k * k;
  const uint32_t blocks = (samples + kBlock - 1) / kBlock;
  std::vector<Sh9> partial(positions.size() * blocks);
  std::vector<uint64_t> block_rays(partial.size(), 0);
  ProbeBake bake;
  bake.complete = run_items(
      jobs, partial.size(),
      [&](uint64_t item) {
        const uint64_t probe = item / blocks;
        const uint32_t block = uint32_t(item % blocks);
        const glm::vec3 p = positions[probe];
        Sh9 sh;
        uint64_t rays = 0;
        for (uint32_t i = block * kBlock; i < std::min(samples, (block + 1) * kBlock); ++i) {
          uint32_t rng = sample_seed(probe ^ (uint64_t(settings.seed) << 32), i, 1);
          const float u = (float(i % k) + next_uniform(rng)) / float(k), v = (float(i / k) + next_uniform(rng)) / float(k);
          const glm::vec3 d = sphere_direction(u, v);
          sh_add(sh, d, tracer.radiance(p, d, settings.bounces, rng, rays), 4.0f * kPi / float(samples));
        }
        if (block == 0 && settings.direct_lights) tracer.deltas(p, rays, [&](const glm::vec3& l, const glm::vec3& e) { sh_add_directional(sh, l, e); });
        partial[item] = sh;
        block_rays[item] = rays;
      },
      control);
  bake.probes.resize(positions.size());
  for (std::size_t i = 0; i < partial.size(); ++i) {  // in block order: the same sum on any worker count
    bake.probes[i / blocks] += partial[i];
    bake.rays += block_rays[i];
  }
  bake.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return bake;
}

glm::vec3 traced_cosine_mean(const TraceScene& scene, const StaticLights& statics, const glm::vec3& p, const glm::vec3& n,
                             uint32_t samples, uint32_t bounces, uint32_t seed) {
  const Tracer tracer(scene, statics);
  const glm::vec3 unit = glm::normalize(n);
  uint64_t rays = 0;
  glm::vec3 sum(0.0f);
  const auto k = static_cast<uint32_t>(std::ceil(std::sqrt(double(std::max(samples, 1u)))));
  for (uint32_t i = 0; i < k * k; ++i) {
    uint32_t rng = sample_seed(seed, i, 2);
    const float u1 = (float(i % k) + next_uniform(rng)) / float(k), u2 = (float(i / k) + next_uniform(rng)) / float(k);
    sum += tracer.radiance(p, cosine_direction(unit, u1, u2), bounces, rng, rays);
  }
  glm::vec3 direct(0.0f);
  tracer.deltas(p, rays, [&](const glm::vec3& l, const glm::vec3& e) { direct += e * std::max(glm::dot(unit, l), 0.0f); });
  return sum / float(k * k) + direct;
}

std::vector<glm::vec3> probe_grid(const render::Bounds& bounds, float spacing, float margin, uint32_t max_probes) {
  glm::vec3 lo = bounds.min + margin, hi = bounds.max - margin;
  if (!detail::finite(lo) || !detail::finite(hi) || !(spacing > 0.0f) || max_probes == 0) return {};
  // Bounds past +-1e37 m are clamped (so that the extent stays a finite float), and the count
  // per axis is taken in double (a huge box over a small spacing would not fit an unsigned int).
  lo = glm::clamp(glm::min(lo, (bounds.min + bounds.max) * 0.5f), glm::vec3(-1e37f), glm::vec3(1e37f));
  hi = glm::clamp(glm::max(hi, lo), glm::vec3(-1e37f), glm::vec3(1e37f));
  for (;;) {
    const glm::dvec3 count = glm::dvec3(glm::floor((hi - lo) / spacing)) + 1.0;  // the float division, as before
    if (count.x * count.y * count.z <= double(max_probes)) {
      const glm::uvec3 n(count);
      std::vector<glm::vec3> out;
      const glm::vec3 offset = ((hi - lo) - glm::vec3(n - 1u) * spacing) * 0.5f;  // centred in the box
      for (uint32_t z = 0; z < n.z; ++z)
        for (uint32_t y = 0; y < n.y; ++y)
          for (uint32_t x = 0; x < n.x; ++x) out.push_back(lo + offset + glm::vec3(x, y, z) * spacing);
      return out;
    }
    spacing *= 1.25f;
  }
}

}  // namespace halogen::bake
