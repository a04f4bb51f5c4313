// The particle system (label `particles`): emission (burst, rate with its fractions carried),
// lifetime, motion under gravity and drag, the spread cone, both caps with their counts, bad
// settings refused with the field named, and every particle bit-identical for 1 and 4 workers.
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/collision.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/particles.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

constexpr float kTick = 1.0f / 60.0f;

struct World {
  ecs::Registry registry;
  ecs::Entity emitter(const ParticleEmitterSettings& s, glm::dvec3 at = glm::dvec3(0.0)) {
    const ecs::Entity e = registry.create();
    WorldTransform w;
    w.world = glm::translate(glm::dmat4(1.0), at);
    w.prev_world = w.world;
    registry.emplace<WorldTransform>(e, w);
    ParticleEmitterComponent c;
    c.settings = s;
    registry.emplace<ParticleEmitterComponent>(e, c);
    return e;
  }
  ParticleEmitterComponent& of(ecs::Entity e) { return registry.write<ParticleEmitterComponent>(e); }
};

// Runs `ticks` ticks of `world` on a scheduler of `workers` threads.
ParticleStats run(World& world, uint32_t workers, int ticks, ParticleSettings settings = {}) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  ParticleSystem system(settings);
  const jobs::JobStatus status = scheduler.run_main([&] {
    for (int t = 0; t < ticks; ++t) system.update(scheduler, world.registry, kTick);
  });
  EXPECT_TRUE(status.ok()) << status.message;
  return system.stats();
}

TEST(Particles, ABurstThenTheRateWithItsFractionsCarriedFromTickToTick) {
  World w;
  ParticleEmitterSettings s;
  s.burst = 7;
  s.rate = 2.5f;  // 2.5 a second at 60 ticks a second: fractions of a particle per tick
  s.lifetime = 100.0f;
  const ecs::Entity e = w.emitter(s);
  run(w, 1, 1);
  EXPECT_EQ(w.of(e).particles.size(), 7u);  // the burst, and no whole particle of the rate yet
  run(w, 1, 119);                           // two seconds in all: 5 from the rate
  EXPECT_EQ(w.of(e).emitted, 12u);
  EXPECT_EQ(w.of(e).particles.size(), 12u);
  w.of(e).emitting = false;
  run(w, 1, 60);
  EXPECT_EQ(w.of(e).emitted, 12u);
}

TEST(Particles, ParticlesDieAtTheEndOfTheirLifetime) {
  World w;
  ParticleEmitterSettings s;
  s.burst = 10;
  s.rate = 0.0f;
  s.lifetime = 0.5f;
  const ecs::Entity e = w.emitter(s);
  run(w, 1, 30);  // ages 29 ticks: 0.483 s
  EXPECT_EQ(w.of(e).particles.size(), 10u);
  run(w, 1, 1);   // 0.5 s
  EXPECT_EQ(w.of(e).particles.size(), 0u);
}

TEST(Particles, MotionFollowsGravityAndDragAtTheFixedTick) {
  World w;
  ParticleEmitterSettings s;
  s.burst = 1;
  s.rate = 0.0f;
  s.lifetime = 10.0f;
  s.spread = 0.0f;
  s.velocity = glm::vec3(3.0f, 0.0f, 0.0f);
  s.gravity = glm::vec3(0.0f, -9.81f, 0.0f);
  const ecs::Entity e = w.emitter(s, {100.0, 5.0, 0.0});
  run(w, 1, 61);  // spawned in the first tick, then 60 steps: one second
  const Particle& p = w.of(e).particles.at(0);
  EXPECT_NEAR(p.position.x, 103.0, 1e-4);
  // Semi-implicit Euler: y = -g dt^2 (1 + 2 + ... + 60) = -g * 0.5083 m after 60 steps.
  EXPECT_NEAR(p.position.y, 5.0 - 9.81 * kTick * kTick * (60.0 * 61.0 / 2.0), 1e-3);
  EXPECT_NEAR(p.velocity.y, -9.81f, 1e-4f);

  World d;
  s.gravity = glm::vec3(0.0f);
  s.drag = 2.0f;
  const ecs::Entity f = d.emitter(s);
  run(d, 1, 61);
  EXPECT_NEAR(d.of(f).particles.at(0).velocity.x, 3.0f * std::pow(1.0f - 2.0f * kTick, 60.0f), 1e-4f);
}

TEST(Particles, EveryParticleLeavesWithinTheSpreadConeOfTheEmittersRotation) {
  World w;
  ParticleEmitterSettings s;
  s.burst = 500;
  s.max_particles = 500;
  s.rate = 0.0f;
  s.spread = 0.4f;
  s.velocity = glm::vec3(0.0f, 2.0f, 0.0f);
  s.gravity = glm::vec3(0.0f);
  const ecs::Entity e = w.emitter(s);
  // The emitter turned to point its +Y along world +X.
  w.registry.write<WorldTransform>(e).world = glm::rotate(glm::dmat4(1.0), glm::radians(-90.0), glm::dvec3(0, 0, 1));
  run(w, 1, 1);
  float widest = 0.0f;
  for (const Particle& p : w.of(e).particles) {
    EXPECT_NEAR(glm::length(p.velocity), 2.0f, 1e-4f);
    widest = std::max(widest, std::acos(std::clamp(p.velocity.x / 2.0f, -1.0f, 1.0f)));
  }
  EXPECT_LE(widest, 0.4f + 1e-4f);
  EXPECT_GT(widest, 0.35f);  // the cone is filled to its edge, not collapsed onto the axis
}

TEST(Particles, BothCapsHoldAndCountWhatTheyRefuse) {
  World w;
  ParticleEmitterSettings s;
  s.burst = 10;
  s.max_particles = 10;
  s.rate = 120.0f;  // 2 a tick, every tick refused while the burst lives
  s.lifetime = 100.0f;
  const ecs::Entity a = w.emitter(s);
  run(w, 1, 10);
  EXPECT_EQ(w.of(a).particles.size(), 10u);
  EXPECT_EQ(w.of(a).dropped, 20u);

  World t;  // three emitters under a total of 25: entity order decides who gets the rest
  s.max_particles = 100;
  const ecs::Entity first = t.emitter(s), second = t.emitter(s), third = t.emitter(s);
  ParticleSettings total;
  total.max_total = 25;
  const ParticleStats stats = run(t, 1, 1, total);
  EXPECT_EQ(t.of(first).particles.size(), 12u);  // burst 10 + rate 2
  EXPECT_EQ(t.of(second).particles.size(), 12u);
  EXPECT_EQ(t.of(third).particles.size(), 1u);
  EXPECT_EQ(stats.dropped, 11u);
  EXPECT_EQ(stats.live, 25u);
  // What the total cap refused is as if never spawned: the stream index, the count and the
  // bounds are those of the one particle kept (the system spawns optimistically and cuts).
  const ParticleEmitterComponent& cut = t.of(third);
  EXPECT_EQ(cut.emitted, 1u);
  EXPECT_EQ(cut.dropped, 11u);
  EXPECT_EQ(stats.spawned, 25u);
  EXPECT_EQ(cut.bounds_min, cut.particles[0].position);
  EXPECT_EQ(cut.bounds_max, cut.particles[0].position);
  World alone;  // the same emitter given room for one particle only: the same particle
  const ecs::Entity only = alone.emitter(s);
  ParticleSettings one;
  one.max_total = 1;
  run(alone, 1, 1, one);
  ASSERT_EQ(alone.of(only).particles.size(), 1u);
  EXPECT_EQ(alone.of(only).particles[0].velocity, cut.particles[0].velocity);
}

// The system's per-tick check (branch-free) accepts exactly what validate_emitter accepts: every
// scalar field at, inside and past its bounds, NaN and infinities, the vectors, the counts.
TEST(Particles, TheBranchFreeCheckAgreesWithValidateEmitter) {
  auto accepted = [](const ParticleEmitterSettings& s) {
    try {
      validate_emitter(s, "x");
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  const float values[] = {-1e30f, -1.0f, -1e-6f, 0.0f, 1e-5f, 1e-4f, 0.5f, 1.0f, 1.0001f, 3.1415927f, 3.2f, 99.0f,
                          100.0f, 100.5f, 600.0f, 601.0f, 1e3f, 1001.0f, 1e6f, 2e6f, INFINITY, -INFINITY, NAN};
  std::vector<float*> (*fields)(ParticleEmitterSettings&) = [](ParticleEmitterSettings& s) {
    return std::vector<float*>{&s.rate,       &s.lifetime,     &s.lifetime_jitter, &s.spread,       &s.speed_jitter,
                               &s.drag,       &s.size_start,   &s.size_end,        &s.sun_exposure, &s.softness,
                               &s.bounce,     &s.friction,     &s.velocity.x,      &s.velocity.z,   &s.gravity.y,
                               &s.color_start.r, &s.color_start.a, &s.color_end.g, &s.color_end.a};
  };
  int checked = 0, refused = 0;
  for (std::size_t f = 0; f < fields(*std::make_unique<ParticleEmitterSettings>()).size(); ++f)
    for (float v : values) {
      ParticleEmitterSettings s;
      *fields(s)[f] = v;
      EXPECT_EQ(emitter_valid(s), accepted(s)) << "field " << f << " = " << v;
      ++checked, refused += accepted(s) ? 0 : 1;
    }
  for (uint32_t max : {0u, 1u, 1000u, kMaxParticlesPerEmitter, kMaxParticlesPerEmitter + 1})
    for (uint32_t burst : {0u, 1u, 1000u, 1001u})
      for (uint32_t frames : {0u, 1u, 2u, render::kParticleSprites, 0xFFFFFFFFu}) {
        ParticleEmitterSettings s;
        s.max_particles = max;
        s.burst = burst;
        s.sprite_frames = frames;
        EXPECT_EQ(emitter_valid(s), accepted(s)) << max << " " << burst << " " << frames;
        ++checked, refused += accepted(s) ? 0 : 1;
      }
  EXPECT_GT(refused, 200);  // both sides of every bound were reached
  EXPECT_GT(checked - refused, 100);
}

TEST(Particles, BadSettingsAreRefusedNamingTheField) {
  auto error = [](ParticleEmitterSettings s) -> std::string {
    try {
      validate_emitter(s, "emitter 'vent'");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ParticleEmitterSettings s;
  EXPECT_EQ(error(s), "");
  s.lifetime = 0.0f;
  EXPECT_NE(error(s).find("emitter 'vent': lifetime is 0.000000"), std::string::npos) << error(s);
  s.lifetime = -1.0f;
  EXPECT_NE(error(s).find("lifetime"), std::string::npos);
  s = {};
  s.velocity.y = NAN;
  EXPECT_NE(error(s).find("emitter 'vent': velocity"), std::string::npos) << error(s);
  s = {};
  s.max_particles = 10000000;
  EXPECT_NE(error(s).find("max_particles is 10000000, outside 1..100000"), std::string::npos) << error(s);
  s = {};
  s.rate = INFINITY;
  EXPECT_NE(error(s).find("rate"), std::string::npos);
  s = {};
  s.burst = s.max_particles + 1;
  EXPECT_NE(error(s).find("burst"), std::string::npos);

  World w;  // the system refuses such an emitter by its entity, before touching any
  s = {};
  s.lifetime = -2.0f;
  w.emitter(s);
  jobs::JobScheduler scheduler(jobs::SchedulerConfig{});
  ParticleSystem system;
  std::string message;
  (void)scheduler.run_main([&] {
    try {
      system.update(scheduler, w.registry, kTick);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
  });
  EXPECT_NE(message.find("ParticleEmitterComponent of entity"), std::string::npos) << message;
  EXPECT_NE(message.find("lifetime"), std::string::npos) << message;
}

TEST(Particles, EveryParticleIsBitIdenticalForOneAndFourWorkers) {
  World one, four;
  for (World* w : {&one, &four})
    for (int i = 0; i < 12; ++i) {
      ParticleEmitterSettings s;
      s.seed = 100 + i;
      s.rate = 90.0f + 10.0f * i;
      s.burst = 20;
      s.lifetime = 1.2f;
      s.lifetime_jitter = 0.5f;
      s.speed_jitter = 0.3f;
      s.spread = 0.8f;
      s.drag = 0.4f;
      s.max_particles = 400;
      w->emitter(s, {2.0 * i, 0.0, -3.0});
    }
  ParticleSettings settings;
  settings.max_total = 3000;
  run(one, 1, 90, settings);
  run(four, 4, 90, settings);
  std::size_t particles = 0;
  std::vector<const ParticleEmitterComponent*> left, right;
  one.registry.view<const ParticleEmitterComponent>().each([&](const ParticleEmitterComponent& c) { left.push_back(&c); });
  four.registry.view<const ParticleEmitterComponent>().each([&](const ParticleEmitterComponent& c) { right.push_back(&c); });
  ASSERT_EQ(left.size(), right.size());
  for (std::size_t i = 0; i < left.size(); ++i) {
    ASSERT_EQ(left[i]->particles.size(), right[i]->particles.size()) << i;
    EXPECT_EQ(left[i]->dropped, right[i]->dropped);
    for (std::size_t k = 0; k < left[i]->particles.size(); ++k) {
      const Particle& p = left[i]->particles[k];
      const Particle& q = right[i]->particles[k];
      EXPECT_TRUE(p.position == q.position && p.velocity == q.velocity && p.age == q.age && p.lifetime == q.lifetime)
          << "emitter " << i << " particle " << k;
      ++particles;
    }
  }
  EXPECT_GT(particles, 1000u);
}

TEST(Particles, CollidingSparksBounceOffTheFloorAndNeverFallThroughIt) {
  // A 20 m floor at y = 0 as the collision world; sparks thrown up and out from 1 m above it.
  CollisionWorld floor;
  const std::vector<glm::vec3> corners = {{-10, 0, -10}, {10, 0, -10}, {10, 0, 10}, {-10, 0, 10}};
  const std::vector<uint32_t> indices = {0, 2, 1, 0, 3, 2};
  floor.add_triangles(corners, indices, glm::mat4(1.0f));
  floor.build();
  ParticleEmitterSettings s = emitter_preset("sparks", "test");
  s.velocity = glm::vec3(0.0f, 4.0f, 0.0f);
  s.lifetime = 2.0f;  // long enough to land
  World w, through;
  const ecs::Entity e = w.emitter(s, {0.0, 1.0, 0.0});
  ParticleEmitterSettings off = s;
  off.collide = false;
  const ecs::Entity f = through.emitter(off, {0.0, 1.0, 0.0});
  ParticleSettings settings;
  settings.collision = &floor;
  uint64_t collisions = 0;
  for (int t = 0; t < 90; ++t) {
    collisions += run(w, 1, 1, settings).collisions;
    for (const Particle& p : w.of(e).particles) ASSERT_GE(p.position.y, 0.0) << "tick " << t;
  }
  run(through, 1, 90, settings);
  EXPECT_GT(collisions, 10u);
  // Without collide the same sparks fall through the floor.
  bool below = false;
  for (const Particle& p : through.of(f).particles) below = below || p.position.y < -0.5;
  EXPECT_TRUE(below);
  s.bounce = 1.5f;
  EXPECT_THROW(validate_emitter(s, "test"), std::invalid_argument);
}

}  // namespace
}  // namespace halogen::gameplay
