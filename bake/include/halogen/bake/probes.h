// Light probes baked by path tracing: at each position, the radiance arriving from every
// direction projected onto SH bands 0 to 2 (sh.h), from the static lights, the suns and the
// sky, over the static geometry (a TraceScene of the level's rigid instances). Per probe:
//   - every local light and sun, seen from the probe with an exact shadow ray, as a delta
//     (projected exactly, no noise);
//   - `samples` rays stratified over the sphere, each returning the sky's gradient where it
//     escapes (the suns' discs are the deltas above, not counted twice) or, where it hits, the
//     surface's diffuse light: emissive + albedo * (direct light with shadow rays + one
//     cosine-sampled bounce), `bounces` deep. Specular is left out of the bounces.
// Samples are seeded per probe and sample and summed in a fixed order: the same result for any
// worker count. What the talk's IBL blends per dynamic object (issue 14 will consume these).
// Called by the bake tool and the bake tests.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/bake/progress.h"
#include "halogen/bake/sh.h"
#include "halogen/bake/trace_scene.h"
#include "halogen/render/frame.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::bake {

// What lights the static scene. The renderer's ambient is not here: baked light replaces it.
struct StaticLights {
  std::vector<render::LocalLight> lights;
  std::vector<render::DirectionalLight> suns;
  render::Sky sky;                // disabled: rays that escape see `background`
  glm::vec3 background{0.0f};
};

struct ProbeBakeSettings {
  uint32_t samples = 1024;  // sphere rays per probe (rounded up to a square, for the strata)
  uint32_t bounces = 2;     // surface bounces after a ray's first hit
  uint32_t seed = 1;
  // The lights seen directly from the probe (suns and local lights, as deltas). false: only the
  // light arriving through the scene (sky, emissive surfaces, bounces of every light), which is
  // what the renderer's IBL wants, its real-time passes adding the direct light (the level bake).
  bool direct_lights = true;
};

struct ProbeBake {
  std::vector<Sh9> probes;  // one per position
  bool complete = false;    // false: cancelled
  double seconds = 0.0;
  uint64_t rays = 0;
};

ProbeBake bake_probes(jobs::JobScheduler& jobs, const TraceScene& scene, const StaticLights& lights,
                      std::span<const glm::vec3> positions, const ProbeBakeSettings& settings, const RunControl& control = {});

// The job items (and progress steps) a bake of `probes` probes takes: per probe, one per 64
// of its samples (rounded up to a square).
uint64_t probe_work_items(std::size_t probes, const ProbeBakeSettings& settings);

// The same estimator without SH: the cosine-weighted mean radiance arriving at `p` around
// normal `n` (irradiance / pi), from the deltas exactly and `samples` cosine-distributed rays.
// The reference the SH projection error is measured against (sh_cosine_mean of the probe).
glm::vec3 traced_cosine_mean(const TraceScene& scene, const StaticLights& lights, const glm::vec3& p, const glm::vec3& n,
                             uint32_t samples, uint32_t bounces, uint32_t seed);

// Probe positions on a regular grid inside `bounds` shrunk by `margin`, `spacing` apart
// (widened so that at most `max_probes` fit). The level's automatic probes.
std::vector<glm::vec3> probe_grid(const render::Bounds& bounds, float spacing, float margin, uint32_t max_probes);

}  // namespace halogen::bake
