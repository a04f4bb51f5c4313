// FrameExtractor::extract_particles (extraction.h): the particle emitters' live particles as
// the renderer's lit quads (render/particles.h).
//   1. gather  (serial, registry order) emitters with live particles whose bounds, grown by
//              their largest particle, meet the view; each gets its run of quads
//   2. emitter parallel_for over the visible emitters: the display position of each particle
//              (between the last two ticks), its view depth, the four lights at the emitter's
//              bounds, with probes its IBL (the probes' blend at its bounds' centre, as an
//              object's, at its quads' corners), and, alpha-blended, its particles'
//              back-to-front order
//   3. quads   parallel_for over chunks of quads: size, colour and atlas frame over life, the
//              four corners facing the camera, each lit (particle_light) unless unlit
//   4. batches one per visible emitter, sorted back to front (stable: registry order on ties)
// Every value comes from the particle and its emitter alone, and each job writes only its own
// range, so the frame is the same for any worker count.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/particles.h"
#include "halogen/render/particles.h"
#include "halogen/render/transparent.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {
namespace {

constexpr std::size_t kQuadsPerJob = 1024;

void check(jobs::JobStatus status, const char* step) {
  if (!status.ok()) throw std::runtime_error(std::string("extraction ") + step + " failed: " + status.message);
}

}  // namespace

void FrameExtractor::extract_particles(jobs::JobScheduler& scheduler, const ecs::Registry& registry,
                                       const render::Frustum& frustum, double alpha, const glm::dvec3& origin,
                                       render::FrameDescription& frame, ExtractionStats& stats) {
  frame.particles.clear();  // (the vertices are resized below: a steady frame re-initialises nothing)
  particle_emitters_.clear();
  emitter_first_quads_.clear();
  // 1. gather
  uint32_t quads = 0;
  registry.view<const ParticleEmitterComponent>().each([&](ecs::Entity, const ParticleEmitterComponent& e) {
    if (e.particles.empty()) return;
    const float grow = 0.5f * std::max(e.settings.size_start, e.settings.size_end);
    const glm::vec3 lo(e.bounds_min - origin), hi(e.bounds_max - origin);
    const glm::vec3 centre = 0.5f * (lo + hi);
    // The display positions lie up to one tick's motion behind the latest.
    const float lag = e.step_seconds * e.max_speed;
    if (!render::sphere_visible(frustum, centre, 0.5f * glm::length(hi - lo) + grow + lag)) {
      ++stats.particle_emitters_culled;
      return;
    }
    const float view_depth = -(frame.view.view * glm::vec4(centre, 1.0f)).z;
    particle_emitters_.push_back({&e, quads, view_depth, {}, glm::vec3(0.0f), glm::vec3(0.0f), {}});
    emitter_first_quads_.push_back(quads);
    quads += static_cast<uint32_t>(e.particles.size());
  });
  stats.particle_emitters = static_cast<uint32_t>(particle_emitters_.size());
  stats.particles = quads;
  frame.particle_vertices.resize(4 * std::size_t(quads));
  if (quads == 0) return;

  // 2. per emitter: display positions and depths, its lights, its order
  particle_positions_.resize(quads);
  particle_depths_.resize(quads);
  particle_order_.resize(quads);
  particle_keys_.resize(quads);
  glm::vec3 sun(0.0f);
  if (!frame.suns.empty()) sun = frame.suns.front().color * frame.suns.front().intensity;
  const glm::mat4& view = frame.view.view;
  const auto view_row = glm::vec4(view[0][2], view[1][2], view[2][2], view[3][2]);  // view-space z of a point
  const glm::vec3 right(view[0][0], view[1][0], view[2][0]), up(view[0][1], view[1][1], view[2][1]);
  const render::Sh9 ambient = render::sh_constant(ambient_);
  check(jobs::parallel_for(scheduler, 0, particle_emitters_.size(), 1,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t i = a; i < b; ++i) {
                               VisibleEmitter& v = particle_emitters_[i];
                               const ParticleEmitterComponent& e = *v.emitter;
                               const double back = double(e.step_seconds) * (1.0 - alpha);
                               render::Bounds bounds{glm::vec3(e.bounds_min - origin), glm::vec3(e.bounds_max - origin)};
                               if (e.settings.lit) {
                                 glm::vec3 base = sun * e.settings.sun_exposure;
                                 v.prebaked = {};
                                 if (probes_ready_)  // the probes' light at its centre stands for the ambient term
                                   v.prebaked = render::particle_ibl_corners(
                                       blend_probes_at(0.5 * (e.bounds_min + e.bounds_max), ambient), right, up);
                                 else
                                   base += frame.ambient;
                                 v.lights = render::prepare_particle_lights(
                                     frame.lights, render::pick_transparent_lights(frame.lights, bounds), base);
                               }
                               const auto n = static_cast<uint32_t>(e.particles.size());
                               glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
                               for (uint32_t k = 0; k < n; ++k) {
                                 const Particle& p = e.particles[k];
                                 // Spawned this tick (age 0): it starts where it is shown.
                                 const glm::dvec3 shown =
                                     p.age > 0.0f ? p.position - glm::dvec3(p.velocity) * back : p.position;
                                 const glm::vec3 pos(shown - origin);
                                 particle_positions_[v.first_quad + k] = pos;
                                 lo = glm::min(lo, pos);
                                 hi = glm::max(hi, pos);
                                 particle_depths_[v.first_quad + k] = -glm::dot(view_row, glm::vec4(pos, 1.0f));
                                 particle_order_[v.first_quad + k] = k;
                               }
                               // Every corner inside: a quad reaches sqrt(2) half-sides from its centre.
                               const float reach = 0.7072f * std::max(e.settings.size_start, e.settings.size_end);
                               v.bounds_min = lo - glm::vec3(reach);
                               v.bounds_max = hi + glm::vec3(reach);
                               if (e.settings.blend == ParticleBlend::alpha) {
                                 // One key each: the depth's bits made to sort descending (far
                                 // first), then the particle's index, so ties keep its order.
                                 uint64_t* keys = particle_keys_.data() + v.first_quad;
                                 for (uint32_t k = 0; k < n; ++k) {
                                   const uint32_t bits = std::bit_cast<uint32_t>(particle_depths_[v.first_quad + k]);
                                   const uint32_t ascending = bits & 0x80000000u ? ~bits : bits | 0x80000000u;
                                   keys[k] = uint64_t(~ascending) << 32 | k;
                                 }
                                 std::sort(keys, keys + n);
                                 for (uint32_t k = 0; k < n; ++k) particle_order_[v.first_quad + k] = uint32_t(keys[k]);
                               }
                             }
                           }),
        "particle emitters");

  // 3. the quads, corners lit
  check(jobs::parallel_for(
            scheduler, 0, quads, kQuadsPerJob,
            [&](std::size_t a, std::size_t b) {
              std::size_t i = std::upper_bound(emitter_first_quads_.begin(), emitter_first_quads_.end(), uint32_t(a)) -
                              emitter_first_quads_.begin() - 1;
              for (std::size_t q = a; q < b; ++q) {
                while (i + 1 < particle_emitters_.size() && particle_emitters_[i + 1].first_quad <= q) ++i;
                const VisibleEmitter& v = particle_emitters_[i];
                const ParticleEmitterSettings& s = v.emitter->settings;
                const uint32_t k = particle_order_[q];
                const Particle& p = v.emitter->particles[k];
                const float t = std::clamp(p.age / p.lifetime, 0.0f, 1.0f);
                const float size = s.size_start + (s.size_end - s.size_start) * t;
                const glm::vec4 colour = glm::mix(s.color_start, s.color_end, t);
                const auto frame_index = std::min(s.sprite_frames - 1, static_cast<uint32_t>(t * float(s.sprite_frames)));
                const uint32_t sprite = static_cast<uint32_t>(s.sprite) + frame_index;
                const glm::vec3 centre = particle_positions_[v.first_quad + k];
                const float coverage = s.blend == ParticleBlend::alpha ? colour.a : 0.0f;
                const glm::vec3 premultiplied = glm::vec3(colour) * colour.a;
                const std::array<glm::vec3, 4> at = render::particle_corners(centre, size, right, up);
                std::array<glm::vec4, 4> colors;
                for (int c = 0; c < 4; ++c)
                  colors[c] = glm::vec4(
                      s.lit ? premultiplied * (render::particle_light(v.lights, at[c]) + v.prebaked[c]) : premultiplied,
                      coverage);
                render::write_particle_corners(&frame.particle_vertices[4 * q], at, sprite, colors);
              }
            }),
        "particle quads");

  // 4. batches, back to front
  frame.particles.reserve(particle_emitters_.size());
  for (const VisibleEmitter& v : particle_emitters_)
    frame.particles.push_back({v.first_quad, static_cast<uint32_t>(v.emitter->particles.size()), v.view_depth,
                               v.emitter->settings.softness, v.bounds_min, v.bounds_max});
  std::stable_sort(frame.particles.begin(), frame.particles.end(),
                   [](const render::ParticleBatch& x, const render::ParticleBatch& y) { return x.view_depth > y.view_depth; });
}

}  // namespace halogen::gameplay
