// Particles (issue 22): ParticleEmitterComponent in the ECS and the system that simulates every
// emitter on the fiber job system, as the design card has it.
//   1. check   (serial, entity order) every emitter's settings, before any is touched
//   2. step    parallel_for over runs of emitters (ParticleSettings::jobs_per_worker per worker,
//              or emitters_per_job each): each emitter's spawns
//              this tick (its burst when it starts, the rate's due, fractions carried to the
//              next tick) within its max_particles; age and remove, integrate gravity and drag
//              (semi-implicit Euler at the fixed tick), spawn, bounds
//   3. cap     (serial, entity order) ParticleSettings::max_total over all emitters: past it an
//              emitter's newest particles are taken back; what a cap refuses is in `dropped`
// Every particle's randomness comes from a hash of the emitter's seed and the particle's index
// (splitmix64), never from a shared generator or the worker that ran it, so a tick's result is
// bit-identical for any worker count and a replay reproduces it. Must run inside a job.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/render/particles.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {

class CollisionWorld;  // collision.h

enum class ParticleBlend : uint8_t { alpha, additive };

// The limits every emitter's settings are checked against (validate_emitter).
inline constexpr uint32_t kMaxParticlesPerEmitter = 100000;
inline constexpr float kMaxParticleRate = 1e6f;        // per second
inline constexpr float kMaxParticleLifetime = 600.0f;  // seconds
inline constexpr float kMaxParticleSpeed = 1e4f;       // m/s, |velocity| and |gravity|

struct ParticleEmitterSettings {
  float rate = 20.0f;      // particles per second while emitting, 0..kMaxParticleRate
  uint32_t burst = 0;      // emitted at once in the tick the emitter starts (at most max_particles)
  float lifetime = 1.5f;   // seconds, in (0, kMaxParticleLifetime]
  float lifetime_jitter = 0.0f;  // 0..1: a particle lives lifetime * (1 - jitter * u), u in [0, 1)
  glm::vec3 velocity{0.0f, 1.0f, 0.0f};  // emitter space (its WorldTransform's rotation), m/s
  float spread = 0.3f;        // radians, 0..pi: the half-angle of the cone around `velocity`
  float speed_jitter = 0.0f;  // 0..1: a particle's speed is |velocity| * (1 - jitter * u)
  glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // world, m/s^2
  float drag = 0.0f;                      // 1/s, >= 0: dv/dt = gravity - drag * v
  float size_start = 0.1f, size_end = 0.1f;  // metres (the side of its quad), over its life
  glm::vec4 color_start{1.0f}, color_end{1.0f, 1.0f, 1.0f, 0.0f};  // linear rgb and alpha, over its life
  ParticleBlend blend = ParticleBlend::alpha;
  // How it is drawn (render/particles.h): the atlas frame, or the first of `sprite_frames`
  // played over a particle's life; lit (the emitter's four lights picked at its bounds, the
  // first sun times `sun_exposure`, the ambient term, at every corner) or, unlit, its colour is
  // the light it emits (sparks, flashes); and the depth over which it fades into the surface
  // behind it.
  render::ParticleSprite sprite = render::ParticleSprite::soft;
  uint32_t sprite_frames = 1;  // 1..kParticleSprites - sprite
  bool lit = true;
  float sun_exposure = 1.0f;  // 0..1: 0 indoors, where the sun does not reach
  float softness = 0.2f;      // metres, 0..100
  // Collision with the level's static geometry (ParticleSettings::collision): a particle whose
  // step crosses a triangle stops on it and bounces, its speed along the normal times `bounce`
  // and along the surface times 1 - `friction` (both 0..1).
  bool collide = false;
  float bounce = 0.3f;
  float friction = 0.3f;
  uint32_t max_particles = 1000;  // alive at once, 1..kMaxParticlesPerEmitter
  uint32_t seed = 1;
};

// Throws std::invalid_argument naming `where` and the field, with its value and range, for a
// non-finite or out-of-range setting (zero or negative lifetime, a request for ten million
// particles, a NaN velocity, ...).
void validate_emitter(const ParticleEmitterSettings& s, const std::string& where);
// Whether validate_emitter accepts `s`, without the message: the per-tick check, branch-free.
bool emitter_valid(const ParticleEmitterSettings& s) noexcept;

// The settings by field name, for the level file and scripts (particle_presets.cpp; the fields
// are the members above, "blend" is "alpha" or "additive", "sprite" a ParticleSprite's name,
// "lit" a boolean). `values` holds the numbers given: one for a scalar, three for a vector, four
// for a colour; `text` a name or "true"/"false". Throws std::invalid_argument naming `where` and
// the key for an unknown key, a wrong count, a fraction where a whole number belongs or an
// unknown name; ranges are validate_emitter's to check, after every field is set.
void set_emitter_field(ParticleEmitterSettings& s, std::string_view key, std::span<const double> values,
                       std::string_view text, const std::string& where);
// Whether `key` is a field set_emitter_field takes a name (text) for, not numbers.
bool emitter_field_is_text(std::string_view key);
// The kinds the game spawns and a level names ("preset"): "steam", "smoke", "dust", "sparks",
// "muzzle_flash". Throws std::invalid_argument naming `where` for another name.
ParticleEmitterSettings emitter_preset(std::string_view name, const std::string& where);

struct Particle {
  glm::dvec3 position{0.0};  // world, metres
  glm::vec3 velocity{0.0f};
  float age = 0.0f;
  float lifetime = 1.0f;
};

// An emitter at its entity's WorldTransform. `settings` are the artist's (validated where they
// enter: the level file, scripts); the rest is the simulation's state.
struct ParticleEmitterComponent {
  ParticleEmitterSettings settings;
  bool emitting = true;   // false: no new particles; the live ones run out
  bool started = false;   // its burst is spent (set by the system)
  double pending = 0.0;   // the rate's fraction of a particle carried to the next tick
  uint64_t emitted = 0;   // particles spawned so far: the index that seeds the next one
  uint64_t dropped = 0;   // spawns a cap refused
  // A one-shot (a shot's flash and sparks): the game destroys its entity once it has started,
  // stopped emitting and its last particle has died.
  bool expires = false;
  float step_seconds = 0.0f;  // the last tick's length: a particle was at position - velocity x this before it
  uint32_t collisions = 0;  // particles the collision world stopped in the last tick
  std::vector<Particle> particles;  // alive, oldest first
  glm::dvec3 bounds_min{0.0}, bounds_max{0.0};  // of the live particles' positions (equal when none)
  float max_speed = 0.0f;  // of the live particles: how far one tick's step can have moved any
};

struct ParticleSettings {
  uint32_t max_total = 200000;       // live particles over all emitters
  // Emitters per simulation job. 0 (the default): jobs_per_worker jobs per worker, of equal
  // emitter counts (a fixed count per job leaves one core idle at the end when the jobs' number
  // is odd: 25 jobs of four emitters split 13 to 12).
  std::size_t emitters_per_job = 0;
  std::size_t jobs_per_worker = 16;
  // What colliding emitters collide with (built, and unchanged while the system runs; read by
  // every simulation job at once); null: nothing, their particles fly through.
  const CollisionWorld* collision = nullptr;
};

struct ParticleStats {
  uint32_t emitters = 0;
  uint64_t live = 0;
  uint64_t spawned = 0;  // this tick
  uint64_t dropped = 0;  // this tick, by either cap
  uint64_t collisions = 0;  // this tick: particles stopped by the collision world
};

class ParticleSystem {
 public:
  explicit ParticleSystem(ParticleSettings settings = {});
  // The world colliding emitters collide with (ParticleSettings::collision).
  void set_collision(const CollisionWorld* world) { settings_.collision = world; }

  // One tick of `dt` seconds for every emitter (callable directly: tests, benchmarks). Throws
  // std::invalid_argument for an emitter whose settings fail validate_emitter (naming it), and
  // std::runtime_error if a job failed.
  void update(jobs::JobScheduler& scheduler, ecs::Registry& registry, float dt);
  // Registers the system ("particles": writes ParticleEmitterComponent, reads WorldTransform),
  // stepping `tick_seconds` each frame. The system and `scheduler` must outlive `systems`' frames.
  void add_to(ecs::Scheduler& systems, jobs::JobScheduler& scheduler, float tick_seconds);

  const ParticleStats& stats() const { return stats_; }

 private:
  template <class World>
  void run(jobs::JobScheduler& scheduler, World& world, float dt);
  void cut_into_jobs(uint32_t workers);  // cuts_, from entries_
  // One emitter's tick: what the main thread's gather gives the jobs, and what each job gives
  // the serial cap and the stats (packed: a line the other core last wrote costs ~50 ns).
  struct Entry {
    ParticleEmitterComponent* emitter;
    const glm::dmat4* world;  // its WorldTransform's (unchanged while the system runs)
  };
  struct Result {
    uint64_t want;         // particles due this tick
    uint32_t live_before;  // alive at the start of the tick
    uint32_t spawned;      // within its max_particles, then within the total cap
    uint32_t collisions;
    uint32_t live_after;   // alive at its end
  };
  std::vector<Entry> entries_;
  std::vector<Result> results_;
  std::vector<std::size_t> cuts_;  // job j steps entries_[cuts_[j], cuts_[j + 1])
  ParticleSettings settings_;
  ParticleStats stats_;
};

}  // namespace halogen::gameplay
