// See particles.h.
#include "halogen/gameplay/particles.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/collision.h"
#include "halogen/gameplay/components.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {
namespace {

constexpr float kPi = 3.14159265358979f;

// splitmix64: the particle's own stream, from the emitter's seed and the particle's index.
struct ParticleRandom {
  uint64_t state;
  ParticleRandom(uint32_t seed, uint64_t index) : state(uint64_t(seed) * 0x9E3779B97F4A7C15ull ^ (index + 1) * 0xBF58476D1CE4E5B9ull) {}
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float unit() { return float(next() >> 40) * (1.0f / 16777216.0f); }  // [0, 1), 24 bits
};

// The checks run for every emitter every tick, in the tick's serial part: the test is inline,
// the message built out of line only on failure.
[[noreturn]] [[gnu::noinline]] void range_error(const std::string& where, const char* field, float v, float lo, float hi) {
  throw std::invalid_argument(where + ": " + field + " is " + std::to_string(v) + ", outside " + std::to_string(lo) + ".." +
                              std::to_string(hi));
}

[[noreturn]] [[gnu::noinline]] void vec_error(const std::string& where, const char* field, glm::vec3 v, float max_length) {
  throw std::invalid_argument(where + ": " + field + " (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                              std::to_string(v.z) + ") is not finite or longer than " + std::to_string(max_length));
}

inline void check_range(const std::string& where, const char* field, float v, float lo, float hi) {
  if (!(v >= lo && v <= hi)) [[unlikely]]  // NaN fails too
    range_error(where, field, v, lo, hi);
}

inline void check_vec(const std::string& where, const char* field, glm::vec3 v, float max_length) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || glm::dot(v, v) > max_length * max_length)
      [[unlikely]]
    vec_error(where, field, v, max_length);
}

Particle spawn(const ParticleEmitterSettings& s, const glm::dmat4& world, uint64_t index) {
  ParticleRandom r(s.seed, index);
  const float u_cone = r.unit(), u_phi = r.unit(), u_speed = r.unit(), u_life = r.unit();
  const float speed = glm::length(s.velocity) * (1.0f - s.speed_jitter * u_speed);
  glm::vec3 dir(0.0f, 1.0f, 0.0f);
  if (speed > 0.0f) {
    const glm::vec3 axis = glm::normalize(s.velocity);
    const glm::vec3 t = glm::normalize(glm::cross(axis, std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    const glm::vec3 b = glm::cross(axis, t);
    const float cos_t = 1.0f - u_cone * (1.0f - std::cos(s.spread));
    const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
    const float phi = 2.0f * kPi * u_phi;
    const glm::vec3 local = axis * cos_t + (t * std::cos(phi) + b * std::sin(phi)) * sin_t;
    const glm::vec3 w = glm::vec3(glm::dmat3(world) * glm::dvec3(local));
    const float len = glm::length(w);
    if (len > 0.0f && std::isfinite(len)) dir = w / len;
  }
  Particle p;
  p.position = glm::dvec3(world[3]);
  p.velocity = dir * speed;
  p.lifetime = s.lifetime * (1.0f - s.lifetime_jitter * u_life);
  return p;
}

// A step from `from` that crossed the collision world: the particle stops just off the surface
// and bounces.
void collide(Particle& p, const glm::dvec3& from, const CollisionWorld& world, const ParticleEmitterSettings& s,
             uint32_t& collisions) {
  const glm::vec3 d(p.position - from);
  const float length = glm::length(d);
  if (!(length > 0.0f)) return;
  const std::optional<RayHit> hit = world.raycast(glm::vec3(from), d, length);
  if (!hit) return;
  const glm::vec3 n = hit->normal;  // facing where the particle came from
  p.position = glm::dvec3(hit->point) + glm::dvec3(n) * 1e-3;
  const glm::vec3 along_normal = glm::dot(p.velocity, n) * n;
  p.velocity = (p.velocity - along_normal) * (1.0f - s.friction) - along_normal * s.bounce;
  ++collisions;
}

void measure(ParticleEmitterComponent& e, const glm::dmat4& world);

// Ages, removes and moves the live particles (stopping colliding ones at the collision world),
// then spawns `count`.
void step(ParticleEmitterComponent& e, const glm::dmat4& world, uint32_t count, float dt, const CollisionWorld* collision) {
  const ParticleEmitterSettings& s = e.settings;
  e.step_seconds = dt;
  e.collisions = 0;
  const CollisionWorld* against = s.collide ? collision : nullptr;
  std::size_t kept = 0;
  for (Particle p : e.particles) {
    p.age += dt;
    if (p.age >= p.lifetime) continue;
    const glm::dvec3 from = p.position;
    p.velocity += (s.gravity - s.drag * p.velocity) * dt;
    p.position += glm::dvec3(p.velocity) * double(dt);
    if (against) collide(p, from, *against, s, e.collisions);
    e.particles[kept++] = p;
  }
  e.particles.resize(kept);
  for (uint32_t k = 0; k < count; ++k) e.particles.push_back(spawn(s, world, e.emitted + k));
  e.emitted += count;
  measure(e, world);
}

// The live particles' bounds and top speed (the vertex jobs' culling and sorting read them).
void measure(ParticleEmitterComponent& e, const glm::dmat4& world) {
  if (e.particles.empty()) {
    e.max_speed = 0.0f;
    e.bounds_min = e.bounds_max = glm::dvec3(world[3]);
    return;
  }
  e.bounds_min = e.bounds_max = e.particles.front().position;
  float max_speed2 = 0.0f;
  for (const Particle& p : e.particles) {
    e.bounds_min = glm::min(e.bounds_min, p.position);
    e.bounds_max = glm::max(e.bounds_max, p.position);
    max_speed2 = std::max(max_speed2, glm::dot(p.velocity, p.velocity));
  }
  e.max_speed = std::sqrt(max_speed2);
}

}  // namespace

namespace {

// The settings' bounds, one list for validate_emitter (which names the first field outside
// them) and emitter_valid (which only says whether any is).
using Settings = ParticleEmitterSettings;
struct Range {
  const char* field;
  float Settings::*member;
  float lo, hi;
};
constexpr Range kRanges[] = {
    {"rate", &Settings::rate, 0.0f, kMaxParticleRate},        {"lifetime", &Settings::lifetime, 1e-4f, kMaxParticleLifetime},
    {"lifetime_jitter", &Settings::lifetime_jitter, 0.0f, 1.0f}, {"spread", &Settings::spread, 0.0f, kPi},
    {"speed_jitter", &Settings::speed_jitter, 0.0f, 1.0f},     {"drag", &Settings::drag, 0.0f, 1e3f},
    {"size_start", &Settings::size_start, 0.0f, 1e3f},         {"size_end", &Settings::size_end, 0.0f, 1e3f},
    {"sun_exposure", &Settings::sun_exposure, 0.0f, 1.0f},     {"softness", &Settings::softness, 0.0f, 100.0f},
    {"bounce", &Settings::bounce, 0.0f, 1.0f},                 {"friction", &Settings::friction, 0.0f, 1.0f}};
struct Vector {
  const char* field;
  glm::vec3 Settings::*member;
};
constexpr Vector kVectors[] = {{"velocity", &Settings::velocity}, {"gravity", &Settings::gravity}};  // |v| <= kMaxParticleSpeed
struct Colour {
  const char* field;
  glm::vec4 Settings::*member;
};
constexpr Colour kColours[] = {{"color_start", &Settings::color_start}, {"color_end", &Settings::color_end}};  // 0..1e3
constexpr float kMaxColour = 1e3f;

bool sprite_fits(const Settings& s) {
  const auto sprite = static_cast<uint32_t>(s.sprite);
  return (sprite < render::kParticleSprites) & (s.sprite_frames >= 1) &
         (uint64_t(sprite) + s.sprite_frames <= render::kParticleSprites);
}

}  // namespace

void validate_emitter(const ParticleEmitterSettings& s, const std::string& where) {
  for (const Range& r : kRanges) check_range(where, r.field, s.*r.member, r.lo, r.hi);
  for (const Vector& v : kVectors) check_vec(where, v.field, s.*v.member, kMaxParticleSpeed);
  for (const Colour& c : kColours)
    for (int i = 0; i < 4; ++i) check_range(where, c.field, (s.*c.member)[i], 0.0f, kMaxColour);
  if (!sprite_fits(s))
    throw std::invalid_argument(where + ": sprite " + std::to_string(static_cast<uint32_t>(s.sprite)) + " with " +
                                std::to_string(s.sprite_frames) + " frames is outside the atlas' " +
                                std::to_string(render::kParticleSprites) + " frames");
  if (s.max_particles < 1 || s.max_particles > kMaxParticlesPerEmitter)
    throw std::invalid_argument(where + ": max_particles is " + std::to_string(s.max_particles) + ", outside 1.." +
                                std::to_string(kMaxParticlesPerEmitter));
  if (s.burst > s.max_particles)
    throw std::invalid_argument(where + ": burst is " + std::to_string(s.burst) + ", more than max_particles (" +
                                std::to_string(s.max_particles) + ")");
}

bool emitter_valid(const ParticleEmitterSettings& s) noexcept {
  // The same checks, each a compare that NaN fails, combined with & (no branch per field).
  bool ok = true;
  for (const Range& r : kRanges) ok &= (s.*r.member >= r.lo) & (s.*r.member <= r.hi);
  for (const Vector& v : kVectors) ok &= glm::dot(s.*v.member, s.*v.member) <= kMaxParticleSpeed * kMaxParticleSpeed;
  for (const Colour& c : kColours)
    for (int i = 0; i < 4; ++i) ok &= ((s.*c.member)[i] >= 0.0f) & ((s.*c.member)[i] <= kMaxColour);
  ok &= sprite_fits(s);
  ok &= (s.max_particles >= 1) & (s.max_particles <= kMaxParticlesPerEmitter) & (s.burst <= s.max_particles);
  return ok;
}

ParticleSystem::ParticleSystem(ParticleSettings settings) : settings_(settings) {
  if (settings_.jobs_per_worker == 0) settings_.jobs_per_worker = 1;
}

void ParticleSystem::update(jobs::JobScheduler& scheduler, ecs::Registry& registry, float dt) {
  run(scheduler, registry, dt);
}

void ParticleSystem::add_to(ecs::Scheduler& systems, jobs::JobScheduler& scheduler, float tick_seconds) {
  systems.add_system("particles", ecs::Access().write<ParticleEmitterComponent>().read<WorldTransform>(),
                     [this, &scheduler, tick_seconds](ecs::SystemContext& ctx) { run(scheduler, ctx, tick_seconds); });
}

void ParticleSystem::cut_into_jobs(uint32_t workers) {
  const std::size_t n = entries_.size();
  cuts_.assign(1, 0);
  if (settings_.emitters_per_job != 0) {
    for (std::size_t i = 0; i < n;) cuts_.push_back(i = std::min(n, i + settings_.emitters_per_job));
    return;
  }
  // jobs_per_worker runs per worker, of n / jobs emitters each (one more for the first
  // n % jobs): a count the workers share evenly. Weighing the runs by live particles would read
  // every emitter's particle count here, on lines the other core wrote last tick (about 50 ns
  // each: more than the balance gains). The cut changes with the worker count; the result does
  // not (every emitter is stepped alone, from its own streams).
  const std::size_t jobs = std::min<std::size_t>(n, std::size_t(std::max<uint32_t>(workers, 1)) * settings_.jobs_per_worker);
  for (std::size_t j = 1; j <= jobs; ++j) cuts_.push_back(j * n / jobs);
}

template <class World>
void ParticleSystem::run(jobs::JobScheduler& scheduler, World& world, float dt) {
  if (!(dt >= 0.0f) || !std::isfinite(dt)) throw std::invalid_argument("particles: tick of " + std::to_string(dt) + " s");
  stats_ = ParticleStats{};
  // 1. the emitters in the registry's order, each checked before any is touched (settings are
  // only read here and by the jobs: their cache lines stay shared between the cores).
  static const glm::dmat4 kOrigin(1.0);
  entries_.clear();
  const ecs::Pool<WorldTransform>* transforms = world.template find_pool<WorldTransform>();
  world.template view<ParticleEmitterComponent>().each([&](ecs::Entity e, ParticleEmitterComponent& em) {
    if (!emitter_valid(em.settings)) [[unlikely]] {
      try {  // the message, naming the entity
        validate_emitter(em.settings, "emitter");
      } catch (const std::invalid_argument& error) {
        throw std::invalid_argument(std::string(error.what()) + " (the ParticleEmitterComponent of entity " +
                                    std::to_string(e.index) + "v" + std::to_string(e.generation) + ")");
      }
    }
    const WorldTransform* w = transforms ? transforms->try_get(e) : nullptr;
    entries_.push_back({&em, w ? &w->world : &kOrigin});
  });
  const std::size_t n = entries_.size();
  results_.resize(n);
  cut_into_jobs(scheduler.worker_count());
  // 2. step, on jobs of runs of emitters: each emitter spawns what it wants within its
  // own max_particles, assuming the total cap leaves room (the tail it spawned is cut below if
  // not: spawning fewer gives the same first particles, each from its own index's stream).
  jobs::Counter counter;
  const CollisionWorld* collision = settings_.collision;
  const jobs::JobStatus status = jobs::parallel_for(
      scheduler, counter, 0, cuts_.size() - 1, 1, [&](std::size_t first_job, std::size_t last_job) {
        for (std::size_t i = cuts_[first_job]; i < cuts_[last_job]; ++i) {
          ParticleEmitterComponent& em = *entries_[i].emitter;
          Result& r = results_[i];
          r.live_before = em.particles.size();  // at most max_particles (1e5)
          const uint64_t own_room = r.live_before < em.settings.max_particles ? em.settings.max_particles - r.live_before : 0;
          r.want = 0;
          if (em.emitting) {
            if (!em.started) r.want += em.settings.burst;
            em.started = true;
            const double due = em.pending + double(em.settings.rate) * double(dt);
            r.want += static_cast<uint64_t>(due);
            em.pending = due - std::floor(due);
          } else {
            em.pending = 0.0;
          }
          r.spawned = static_cast<uint32_t>(std::min(r.want, own_room));
          em.dropped += r.want - r.spawned;
          step(em, *entries_[i].world, r.spawned, dt, collision);
          r.collisions = em.collisions;
          r.live_after = static_cast<uint32_t>(em.particles.size());
        }
      });
  if (!status.ok())
    throw std::runtime_error(std::string("particles: a simulation job failed: ") +
                             (counter.failed() ? counter.error_message() : status.message));
  // 3. the total cap, serially in the registry's order, so it falls the same way every run; it
  // counts the particles alive at the start of the tick (those that die in it free their places
  // next tick). Past it, an emitter's newest particles are taken back.
  uint64_t total = 0, spawned = 0;
  for (const Result& r : results_) total += r.live_before, spawned += r.spawned;
  uint64_t room = total < settings_.max_total ? settings_.max_total - total : 0;
  if (spawned > room) {
    for (std::size_t i = 0; i < n; ++i) {
      Result& r = results_[i];
      const uint64_t keep = std::min<uint64_t>(r.spawned, room);
      room -= keep;
      if (keep == r.spawned) continue;
      ParticleEmitterComponent& em = *entries_[i].emitter;
      const uint64_t cut = r.spawned - keep;
      em.particles.resize(em.particles.size() - cut);
      em.emitted -= cut;
      em.dropped += cut;
      measure(em, *entries_[i].world);
      r.spawned = static_cast<uint32_t>(keep);
      r.live_after = static_cast<uint32_t>(em.particles.size());
    }
  }
  stats_.emitters = static_cast<uint32_t>(n);
  for (const Result& r : results_) {
    stats_.spawned += r.spawned;
    stats_.dropped += r.want - r.spawned;
    stats_.collisions += r.collisions;
    stats_.live += r.live_after;
  }
}

template void ParticleSystem::run<ecs::Registry>(jobs::JobScheduler&, ecs::Registry&, float);
template void ParticleSystem::run<ecs::SystemContext>(jobs::JobScheduler&, ecs::SystemContext&, float);

}  // namespace halogen::gameplay
