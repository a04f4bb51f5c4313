// PlayerController: scripted walks against a CollisionWorld. Every tick of every walk checks
// that the capsule is not inside geometry (an overlap query with the exact radius). Walls at
// many angles, ledges, 50 and 200 m/s into a 5 cm wall, ramps, steep slopes, stairs, crouching
// under a low ceiling, jumping only from the ground, determinism to the bit, interpolation,
// and the shot / use rays with their events.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/gameplay/player.h"
#include "halogen/testing/second_process.h"

namespace halogen::gameplay {
namespace {

constexpr float kDt = 1.0f / 60.0f;
constexpr float kPi = 3.14159265358979f;

void add_aabb(CollisionWorld& w, glm::vec3 lo, glm::vec3 hi, uint64_t id = kNoUserId) {
  w.add_box((hi - lo) * 0.5f, glm::translate(glm::mat4(1.0f), (lo + hi) * 0.5f), id);
}

// A 100 x 100 m floor with its top at y = 0.
void add_floor(CollisionWorld& w) { add_aabb(w, {-50, -1, -50}, {50, 0, 50}, 1); }

// Runs `ticks` updates with a fixed input; `check` sees the controller after each tick.
// Every tick asserts the capsule does not overlap the level.
void run(PlayerController& p, const CollisionWorld& w, const PlayerInput& in, int ticks,
         const std::function<void(const PlayerController&, const PlayerTickResult&, int)>& check = {}) {
  for (int t = 0; t < ticks; ++t) {
    const PlayerTickResult r = p.update(w, in, kDt);
    ASSERT_FALSE(w.overlap_capsule(p.capsule()))
        << "inside geometry at tick " << t << ": " << p.state().position.x << ", " << p.state().position.y << ", "
        << p.state().position.z;
    if (check) check(p, r, t);
  }
}

PlayerInput walk(float x, float y) {
  PlayerInput in;
  in.move = {x, y};
  return in;
}

TEST(Player, SettlesOnTheFloorAndRestsThere) {
  CollisionWorld w;
  add_floor(w);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 1.0f, 0.0f});
  run(p, w, {}, 120);
  EXPECT_TRUE(p.state().grounded);
  EXPECT_GE(p.state().position.y, 0.0f);
  EXPECT_LE(p.state().position.y, 2.0f * p.settings().skin);
  EXPECT_EQ(p.state().velocity, glm::vec3(0.0f));
  const glm::vec3 rest = p.state().position;
  run(p, w, {}, 60);
  EXPECT_EQ(p.state().position, rest) << "no creeping at rest";
}

TEST(Player, WalksAtWalkSpeedWhereItLooksAndStopsWithFriction) {
  CollisionWorld w;
  add_floor(w);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 10);
  run(p, w, walk(0.0f, 1.0f), 60);
  EXPECT_NEAR(p.state().velocity.z, -5.0f, 1e-4f);  // yaw 0 looks down -Z
  EXPECT_NEAR(p.state().velocity.x, 0.0f, 1e-6f);
  EXPECT_LT(p.state().position.z, -4.0f);
  // Turn right by 90 degrees (in 30 ticks), then walk: along +X.
  PlayerInput turn;
  turn.look_delta = {kPi / 2.0f / 30.0f, 0.0f};
  run(p, w, turn, 30);
  EXPECT_NEAR(p.state().yaw, -kPi / 2.0f, 1e-5f);
  const float x0 = p.state().position.x;
  run(p, w, walk(0.0f, 1.0f), 60);
  EXPECT_NEAR(p.state().velocity.x, 5.0f, 1e-3f);
  EXPECT_GT(p.state().position.x, x0 + 4.0f);
  // Strafe left (move.x < 0) from there: -Z. Diagonal input is not faster than straight.
  run(p, w, walk(-1.0f, 1.0f), 60);
  EXPECT_NEAR(glm::length(p.state().velocity), 5.0f, 1e-3f);
  run(p, w, {}, 30);
  EXPECT_EQ(p.state().velocity, glm::vec3(0.0f)) << "friction stops the player";
  EXPECT_TRUE(p.state().grounded);
}

TEST(Player, PitchIsClampedAndYawWraps) {
  CollisionWorld w;
  w.build();
  PlayerController p;
  PlayerInput up;
  up.look_delta = {0.3f, 0.2f};
  for (int i = 0; i < 100; ++i) p.update(w, up, kDt);
  EXPECT_FLOAT_EQ(p.state().pitch, p.settings().max_pitch);
  EXPECT_GE(p.state().yaw, -kPi);
  EXPECT_LE(p.state().yaw, kPi);
  const glm::vec3 view = view_direction(p.state().yaw, p.state().pitch);
  EXPECT_NEAR(glm::length(view), 1.0f, 1e-6f);
  EXPECT_GT(view.y, 0.99f);
  up.look_delta = {0.0f, -10.0f};  // more than pi per tick is clamped, then pitch is
  p.update(w, up, kDt);
  EXPECT_GE(p.state().pitch, -p.settings().max_pitch);
}

TEST(Player, WalkingIntoWallsAtAnyAngleNeverEntersThemAndSlidesAlong) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-20, 0, -5.2f}, {20, 3, -5}, 2);  // a wall across -Z, its face at z = -5
  w.build();
  for (int deg = 0; deg <= 85; deg += 5) {
    SCOPED_TRACE(::testing::Message() << deg << " degrees from the wall's normal");
    PlayerController p;
    const float yaw = -static_cast<float>(deg) * kPi / 180.0f;  // turned right
    p.spawn({0.0f, 0.0f, -4.0f}, yaw);  // 0.65 m from touching the wall
    run(p, w, {}, 5);
    run(p, w, walk(0.0f, 1.0f), 150);
    const PlayerState& s = p.state();
    EXPECT_GE(s.position.z, -5.0f + p.settings().radius) << "inside the wall";
    EXPECT_LE(s.position.z, -5.0f + p.settings().radius + 0.02f) << "stopped short of the wall";
    EXPECT_TRUE(s.grounded);
    EXPECT_NEAR(s.position.y, 0.0f, 0.01f) << "pushed up or down by the wall";
    EXPECT_GE(s.position.x, -1e-4f) << "pushed sideways";
    if (deg >= 30) {  // (at shallow angles friction eats the little sideways speed left)
      EXPECT_GT(s.position.x, 1.0f) << "slides along the wall";
    }
  }
}

TEST(Player, ACornerHoldsThePlayerWithoutJitter) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-20, 0, -5.2f}, {20, 3, -5});  // face z = -5
  add_aabb(w, {3, 0, -20}, {3.2f, 3, 20});    // face x = 3
  // And an acute wedge: a wall at 30 degrees to the first.
  w.add_box({0.1f, 1.5f, 6.0f},
            glm::rotate(glm::translate(glm::mat4(1.0f), {-6, 1.5f, -2}), glm::radians(-60.0f), {0, 1, 0}));
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f}, -kPi / 4.0f);  // facing the corner (+X, -Z)
  run(p, w, walk(0.0f, 1.0f), 120);
  const glm::vec3 a = p.state().position;
  EXPECT_NEAR(a.x, 3.0f - 0.35f, 0.03f);
  EXPECT_NEAR(a.z, -5.0f + 0.35f, 0.03f);
  run(p, w, walk(0.0f, 1.0f), 30);
  EXPECT_LT(glm::length(p.state().position - a), 1e-3f);
  // Into the wedge on the other side.
  p.spawn({-2.0f, 0.0f, -3.0f}, kPi / 2.0f);
  run(p, w, walk(0.0f, 1.0f), 240);
  run(p, w, walk(0.7f, 1.0f), 120);
  run(p, w, walk(-0.7f, 1.0f), 120);
}

TEST(Player, WalkingOffALedgeFallsAndLandsOnTheFloorBelowNeverThrough) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-5, 0, -5}, {5, 2, 5}, 3);  // a 2 m platform
  w.build();
  PlayerController p;
  p.spawn({0.0f, 2.0f, 0.0f});
  run(p, w, {}, 5);
  ASSERT_TRUE(p.state().grounded);
  bool fell = false, landed = false;
  float lowest = 10.0f;
  run(p, w, walk(0.0f, 1.0f), 240, [&](const PlayerController& c, const PlayerTickResult& r, int) {
    if (!c.state().grounded) fell = true;
    if (r.landed && c.state().position.y < 1.0f) landed = true;
    lowest = std::min(lowest, c.state().position.y);
  });
  EXPECT_TRUE(fell);
  EXPECT_TRUE(landed);
  EXPECT_GE(lowest, 0.0f) << "below the floor";
  EXPECT_TRUE(p.state().grounded);
  EXPECT_LT(p.state().position.y, 0.01f);
  EXPECT_LT(p.state().position.z, -5.0f - 0.35f);
}

// A 5 cm wall; the player is launched into it at `speed`, its velocity re-applied every tick.
void launch_into_thin_wall(float speed, float dt) {
  CollisionWorld w;
  add_aabb(w, {-1000, -1, -1000}, {1000, 0, 1000});
  add_aabb(w, {10.0f, 0.0f, -1000.0f}, {10.05f, 3.0f, 1000.0f});
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  for (int t = 0; t < 120; ++t) {
    p.set_velocity({speed, 0.0f, 0.3f * speed * std::sin(0.1f * t)});
    p.update(w, {}, dt);
    ASSERT_FALSE(w.overlap_capsule(p.capsule())) << "tick " << t;
    ASSERT_LE(p.state().position.x, 10.0f - 0.35f) << "through the wall at tick " << t;
  }
  EXPECT_GT(p.state().position.x, 10.0f - 0.35f - 0.05f) << "reached the wall";
}

TEST(Player, At50And200MetresPerSecondAThinWallIsNeverPassed) {
  launch_into_thin_wall(50.0f, kDt);
  launch_into_thin_wall(200.0f, kDt);
  launch_into_thin_wall(200.0f, 1000.0f);  // a huge dt is clamped, and swept anyway
}

TEST(Player, FallingAt200MetresPerSecondOntoAThinSlabLandsOnIt) {
  CollisionWorld w;
  add_aabb(w, {-10, -0.05f, -10}, {10, 0, 10});
  w.build();
  PlayerController p;
  p.spawn({0.0f, 150.0f, 0.0f});
  p.set_velocity({0.0f, -200.0f, 0.0f});
  run(p, w, {}, 90, [](const PlayerController& c, const PlayerTickResult&, int t) {
    ASSERT_GE(c.state().position.y, 0.0f) << "tick " << t;
  });
  EXPECT_TRUE(p.state().grounded);
}

// A ramp rising towards -Z at `deg` degrees from z = -2, 6 m long (horizontally), with a
// platform at its top.
void add_ramp(CollisionWorld& w, float deg) {
  const float run_len = 6.0f, h = run_len * std::tan(glm::radians(deg));
  const glm::vec3 p[] = {{-3, 0, -2}, {3, 0, -2}, {3, h, -2 - run_len}, {-3, h, -2 - run_len},
                         {-3, 0, -2 - run_len}, {3, 0, -2 - run_len}};
  const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 1, 5, 2};  // slope and the two side faces
  w.add_triangles(p, idx, glm::mat4(1.0f), 4);
  add_aabb(w, {-3, 0, -2 - run_len - 6}, {3, h, -2 - run_len}, 5);
}

TEST(Player, WalksUpAndDownARampStayingOnIt) {
  CollisionWorld w;
  add_floor(w);
  add_ramp(w, 25.0f);
  w.build();
  const float top = 6.0f * std::tan(glm::radians(25.0f));
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 5);
  int airborne = 0;
  run(p, w, walk(0.0f, 1.0f), 150, [&](const PlayerController& c, const PlayerTickResult&, int) {
    if (!c.state().grounded) ++airborne;
  });
  EXPECT_EQ(airborne, 0);
  EXPECT_NEAR(p.state().position.y, top, 0.02f);
  EXPECT_LT(p.state().position.z, -8.5f);
  // Turn round and walk down: grounded all the way (snapped to the slope), back on the floor.
  p.spawn(p.state().position, kPi);
  run(p, w, {}, 5);
  run(p, w, walk(0.0f, 1.0f), 150, [&](const PlayerController& c, const PlayerTickResult&, int) {
    if (!c.state().grounded) ++airborne;
    ASSERT_LT(c.state().position.y, top + 0.02f);
  });
  EXPECT_EQ(airborne, 0);
  EXPECT_NEAR(p.state().position.y, 0.0f, 0.01f);
  EXPECT_GT(p.state().position.z, 0.0f);
}

TEST(Player, ASlopeSteeperThanTheLimitCannotBeWalkedUp) {
  CollisionWorld w;
  add_floor(w);
  add_ramp(w, 60.0f);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  float highest = 0.0f;
  run(p, w, walk(0.0f, 1.0f), 240, [&](const PlayerController& c, const PlayerTickResult&, int) {
    highest = std::max(highest, c.state().position.y);
  });
  EXPECT_LT(highest, p.settings().step_height + 0.35f);
  EXPECT_GT(p.state().position.z, -3.0f);
}

// Eight steps of `rise` x 0.3 m towards -Z from z = -2, and a landing.
void add_stairs(CollisionWorld& w, float rise) {
  for (int i = 0; i < 8; ++i)
    add_aabb(w, {-2, 0, -2 - 0.3f * (i + 1)}, {2, rise * (i + 1), -2 - 0.3f * i}, 10 + static_cast<uint64_t>(i));
  add_aabb(w, {-2, 0, -2 - 2.4f - 4.0f}, {2, rise * 8, -2 - 2.4f}, 20);
}

TEST(Player, ClimbsAndDescendsStairsOfSmallSteps) {
  for (bool crouched : {false, true}) {
    SCOPED_TRACE(crouched ? "crouched" : "standing");
    CollisionWorld w;
    add_floor(w);
    add_stairs(w, 0.2f);
    w.build();
    PlayerController p;
    p.spawn({0.0f, 0.0f, 0.0f});
    run(p, w, {}, 5);
    PlayerInput up = walk(0.0f, 1.0f);
    up.crouch = crouched;
    int steps = 0;
    const int ticks = crouched ? 140 : 70;  // about 5.8 m: onto the landing, not off its far end
    run(p, w, up, ticks, [&](const PlayerController&, const PlayerTickResult& r, int) {
      steps += r.stepped_up ? 1 : 0;
    });
    EXPECT_NEAR(p.state().position.y, 1.6f, 0.01f) << "at the top";
    EXPECT_LT(p.state().position.z, -4.4f - 0.35f);
    EXPECT_GE(steps, 4);
    EXPECT_TRUE(p.state().grounded);
    p.spawn(p.state().position, kPi);
    run(p, w, {}, 5);
    float lowest_ground = 2.0f;
    run(p, w, up, ticks, [&](const PlayerController& c, const PlayerTickResult&, int) {
      if (c.state().grounded) lowest_ground = std::min(lowest_ground, c.state().position.y);
    });
    EXPECT_NEAR(p.state().position.y, 0.0f, 0.01f) << "at the bottom";
    EXPECT_GT(p.state().position.z, -1.5f);
  }
}

TEST(Player, AStepHigherThanTheStepHeightBlocks) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-2, 0, -4}, {2, 0.45f, -3}, 2);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, walk(0.0f, 1.0f), 120);
  EXPECT_NEAR(p.state().position.y, 0.0f, 0.01f);
  EXPECT_GT(p.state().position.z, -3.0f);
}

TEST(Player, CrouchesUnderALowCeilingAndStandsOnlyWhenClear) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-5, 1.5f, -10}, {5, 2.0f, -4}, 2);  // ceiling 1.5 m high over z in [-10, -4]
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, walk(0.0f, 1.0f), 120);
  EXPECT_GT(p.state().position.z, -4.0f) << "standing, the head stops at the ceiling's edge";
  EXPECT_FALSE(p.state().crouched);
  EXPECT_NEAR(p.state().position.y, 0.0f, 0.01f);
  PlayerInput crouch = walk(0.0f, 1.0f);
  crouch.crouch = true;
  run(p, w, crouch, 60);
  EXPECT_TRUE(p.state().crouched);
  EXPECT_LT(p.state().position.z, -5.0f) << "crouched, it passes under";
  EXPECT_NEAR(p.state().eye_height, p.settings().crouch_eye_height, 1e-6f);
  // Let go of crouch under the ceiling: stays crouched, keeps walking (slowly) until clear.
  bool stood_under = false;
  run(p, w, walk(0.0f, 1.0f), 240, [&](const PlayerController& c, const PlayerTickResult&, int) {
    if (!c.state().crouched && c.state().position.z > -10.0f - 0.34f) stood_under = true;
  });
  EXPECT_FALSE(stood_under) << "stood up with no head room";
  EXPECT_FALSE(p.state().crouched) << "stood up once clear";
  EXPECT_LT(p.state().position.z, -10.3f);
  EXPECT_NEAR(p.state().eye_height, p.settings().stand_eye_height, 1e-6f);
}

TEST(Player, JumpsOnlyFromTheGround) {
  CollisionWorld w;
  add_floor(w);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 10);
  PlayerInput jump;
  jump.jump = true;
  int jumps = 0;
  float top = 0.0f;
  run(p, w, jump, 200, [&](const PlayerController& c, const PlayerTickResult& r, int) {
    if (r.jumped) {
      ++jumps;
      EXPECT_TRUE(c.previous_state().grounded) << "jumped in the air";
    } else if (!c.state().grounded && !c.previous_state().grounded) {
      EXPECT_LT(c.state().velocity.y, c.previous_state().velocity.y) << "held jump does nothing in the air";
    }
    top = std::max(top, c.state().position.y);
  });
  // Airtime of one jump: 2 * 6 / 18 s = 40 ticks; 200 ticks hold 5 jumps, no more.
  EXPECT_GE(jumps, 4);
  EXPECT_LE(jumps, 5);
  EXPECT_NEAR(top, 1.0f, 0.06f);
  // Walking off a ledge and pressing jump in the air: no jump.
  CollisionWorld ledge;
  add_floor(ledge);
  add_aabb(ledge, {-5, 0, -5}, {5, 3, 5});
  ledge.build();
  p.spawn({0.0f, 3.0f, 4.0f}, kPi);  // facing +Z, 1 m from the edge
  run(p, ledge, {}, 5);
  run(p, ledge, walk(0.0f, 1.0f), 40);
  ASSERT_FALSE(p.state().grounded);
  const PlayerTickResult r = p.update(ledge, jump, kDt);
  EXPECT_FALSE(r.jumped);
  EXPECT_LT(p.state().velocity.y, 0.0f);
}

// A cluttered room: floor, stairs, ramp, boxes, a ledge, walls; inputs from raw mt19937 bits (the
// engine's only portable guarantee: uniform_real_distribution may differ between libraries).
struct Replay {
  CollisionWorld world;
  Replay() {
    add_floor(world);
    add_stairs(world, 0.2f);
    add_ramp(world, 20.0f);
    add_aabb(world, {4, 0, -6}, {8, 1.2f, -2});
    // Walls round a 50 x 50 m room (4 m: too high to jump).
    add_aabb(world, {-26, 0, -26}, {26, 4, -25});
    add_aabb(world, {-26, 0, 25}, {26, 4, 26});
    add_aabb(world, {-26, 0, -25}, {-25, 4, 25});
    add_aabb(world, {25, 0, -25}, {26, 4, 25});
    std::mt19937 rng(99);
    for (int i = 0; i < 40; ++i) {
      const float x = static_cast<float>(rng() % 2000) / 100.0f - 10.0f;
      const float z = static_cast<float>(rng() % 2000) / 100.0f - 10.0f;
      const float h = static_cast<float>(rng() % 100) / 100.0f + 0.1f;
      world.add_box({0.4f, h, 0.3f}, glm::rotate(glm::translate(glm::mat4(1.0f), {x + 10.0f, h, z + 10.0f}),
                                                 static_cast<float>(rng() % 628) / 100.0f, {0, 1, 0}));
    }
    world.build();
  }
  static PlayerInput input(std::mt19937& rng, int tick) {
    auto unit = [&] { return static_cast<float>(rng() >> 8) * (2.0f / 16777216.0f) - 1.0f; };
    PlayerInput in;
    in.move = {unit(), unit() * 0.5f + 0.5f};
    in.look_delta = {unit() * 0.05f, unit() * 0.02f};
    in.jump = rng() % 50 == 0;
    in.crouch = (tick / 120) % 4 == 3;
    in.fire = rng() % 7 == 0;
    in.use = rng() % 30 == 0;
    in.flashlight_toggle = rng() % 90 == 0;
    return in;
  }
};

uint64_t hash_state(uint64_t h, const PlayerState& s) {
  auto mix = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(&s.position, sizeof s.position);
  mix(&s.velocity, sizeof s.velocity);
  mix(&s.yaw, sizeof s.yaw);
  mix(&s.pitch, sizeof s.pitch);
  mix(&s.eye_height, sizeof s.eye_height);
  const uint8_t flags = static_cast<uint8_t>(s.grounded | s.crouched << 1 | s.flashlight_on << 2);
  mix(&flags, 1);
  return h;
}

struct ReplayCounts {
  int step_ups = 0, jumps = 0, landings = 0, hits = 0, crouched = 0;
};

uint64_t run_replay(const Replay& level, std::vector<PlayerState>* states, ReplayCounts* counts = nullptr) {
  PlayerController p;
  p.spawn({0.0f, 0.5f, 2.0f}, 0.3f);
  std::mt19937 rng(2024);
  uint64_t h = 1469598103934665603ull;
  for (int t = 0; t < 3000; ++t) {
    const PlayerTickResult r = p.update(level.world, Replay::input(rng, t), kDt);
    h = hash_state(h, p.state());
    if (counts) {
      counts->step_ups += r.stepped_up;
      counts->jumps += r.jumped;
      counts->landings += r.landed;
      counts->hits += r.fire_hit.has_value();
      counts->crouched += p.state().crouched;
    }
    if (r.fire_hit) h = hash_state(h, PlayerState{.position = r.fire_hit->point, .velocity = r.fire_hit->normal});
    if (states) states->push_back(p.state());
  }
  return h;
}

// The run again in a second process (another address-space layout and heap): the BVH, every
// tick's position and velocity and the hash are the same to the bit.
TEST(Player, TheSameInputsGiveBitIdenticalRunsInASecondProcess) {
  const Replay a;
  std::vector<PlayerState> sa;
  ReplayCounts counts;
  const uint64_t ha = run_replay(a, &sa, &counts);
  std::string bits;
  auto append = [&bits](const void* p, std::size_t n) { bits.append(static_cast<const char*>(p), n); };
  const uint64_t bvh = a.world.bvh_hash();
  append(&bvh, sizeof bvh);
  append(&ha, sizeof ha);
  for (const PlayerState& s : sa) {
    append(&s.position, sizeof s.position);
    append(&s.velocity, sizeof s.velocity);
  }
  const std::string other = halogen::testing::result_of_a_second_process(bits);
  ASSERT_EQ(other.size(), bits.size());
  constexpr std::size_t kHead = 2 * sizeof(uint64_t), kTick = 2 * sizeof(glm::vec3);
  EXPECT_EQ(other.substr(0, kHead), bits.substr(0, kHead)) << "the BVH or the hash differs";
  for (std::size_t i = 0; i < sa.size(); ++i)
    ASSERT_EQ(other.compare(kHead + i * kTick, kTick, bits, kHead + i * kTick, kTick), 0) << "tick " << i;
  // The walk went somewhere and did things: not stuck at the spawn.
  EXPECT_GE(counts.step_ups, 2);
  EXPECT_GE(counts.jumps, 10);
  EXPECT_GE(counts.landings, 10);
  EXPECT_GE(counts.hits, 50);
  EXPECT_GE(counts.crouched, 500);
  float travelled = 0.0f;
  for (std::size_t i = 1; i < sa.size(); ++i) travelled += glm::length(sa[i].position - sa[i - 1].position);
  EXPECT_GT(travelled, 50.0f);
  for (const PlayerState& s : sa) ASSERT_FALSE(a.world.overlap_capsule(player_capsule({}, s.position, s.crouched)));
}

// The replay's hash on the machine that wrote this test. Any machine must reproduce it: a
// difference means the simulation is not portable (FP contraction, libm, uninitialised data).
// A deliberate change of the controller or the level changes it: update the constant then.
TEST(Player, ReplayReproducesTheRecordedHash) {
  const Replay level;
  const uint64_t h = run_replay(level, nullptr);
  EXPECT_EQ(h, 0x4925ba5aca3951adull) << "replay hash now 0x" << std::hex << h;
}

TEST(Player, InterpolationBlendsBetweenTicksAndSnapsAcrossASpawn) {
  CollisionWorld w;
  add_floor(w);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f}, 3.0f);
  run(p, w, {}, 5);
  PlayerInput in = walk(1.0f, 1.0f);
  run(p, w, in, 60);
  in.look_delta = {-0.4f, 0.1f};  // turn left from 3.0 across +pi
  run(p, w, in, 1);
  const PlayerState& a = p.previous_state();
  const PlayerState& b = p.state();
  ASSERT_GT(glm::length(b.position - a.position), 0.05f);
  ASSERT_LT(b.yaw, 0.0f) << "wrapped";
  const glm::dmat4 m0 = interpolate_eye_transform(a, b, 0.0f), m1 = interpolate_eye_transform(a, b, 1.0f);
  const glm::dmat4 e0 = eye_transform(a), e1 = eye_transform(b);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(m0[c][r], e0[c][r], 1e-6f);
      EXPECT_NEAR(m1[c][r], e1[c][r], 1e-6f);
    }
  const glm::dmat4 mid = interpolate_eye_transform(a, b, 0.5f);
  const glm::vec3 expected = (a.position + b.position) * 0.5f + glm::vec3(0, (a.eye_height + b.eye_height) * 0.5f, 0);
  EXPECT_NEAR(glm::length(glm::vec3(mid[3]) - expected), 0.0f, 1e-5f);
  // The view turned the short way: the halfway view lies between the two, not behind them.
  const glm::vec3 fa = -glm::vec3(e0[2]), fb = -glm::vec3(e1[2]), fm = -glm::vec3(mid[2]);
  EXPECT_GT(glm::dot(fm, glm::normalize(fa + fb)), 0.999f);
  EXPECT_NEAR(glm::length(fm), 1.0f, 1e-5f);
  // Columns stay orthonormal.
  EXPECT_NEAR(glm::dot(glm::vec3(mid[0]), glm::vec3(mid[1])), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::vec3(mid[0]), glm::vec3(mid[2])), 0.0f, 1e-6f);
  // Out-of-range alpha is clamped, NaN gives the current tick.
  EXPECT_EQ(interpolate_eye_transform(a, b, 7.0f), e1);
  EXPECT_EQ(interpolate_eye_transform(a, b, std::nanf("")), e1);
  // The eye transform's view is view_direction().
  const glm::vec3 v = view_direction(b.yaw, b.pitch);
  EXPECT_NEAR(glm::length(-glm::vec3(e1[2]) - v), 0.0f, 1e-6f);
  // Across a spawn there is nothing to blend.
  const PlayerState before = p.state();
  p.spawn({30.0f, 0.0f, 30.0f});
  EXPECT_EQ(interpolate_eye_transform(before, p.state(), 0.5f), eye_transform(p.state()));
}

TEST(Player, FireHitsWhatTheEyeSeesAndRaisesAHitEventWithADecal) {
  CollisionWorld w;
  add_floor(w);
  const ecs::Entity target{42, 3};
  add_aabb(w, {-5, 0, -10.2f}, {5, 4, -10}, entity_user_id(target));
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 5);
  PlayerInput fire;
  fire.fire = true;
  const PlayerTickResult r = p.update(w, fire, kDt);
  ASSERT_TRUE(r.fired);
  ASSERT_TRUE(r.fire_hit.has_value());
  EXPECT_NEAR(r.fire_hit->distance, 10.0f, 1e-4f);
  EXPECT_NEAR(r.fire_hit->point.y, p.eye_position().y, 1e-5f);
  EXPECT_EQ(r.fire_hit->normal, glm::vec3(0, 0, 1));
  EXPECT_EQ(entity_from_user_id(r.fire_hit->user_id), target);

  EventQueue events;
  const ecs::Entity player{1, 1};
  raise_player_events(r, player, events);
  events.advance();
  ASSERT_EQ(events.current().size(), 1u);
  const Event& e = events.current()[0];
  EXPECT_EQ(e.name, "hit");
  EXPECT_EQ(e.entity, target);
  EXPECT_EQ(e.source, player);
  EXPECT_EQ(e.position, r.fire_hit->point);
  EXPECT_EQ(e.normal, r.fire_hit->normal);
  DecalComponent proto;
  proto.size = glm::vec2(0.2f);
  proto.lifetime = 30.0f;
  const DecalRequest d = impact_decal(*r.fire_hit, proto);
  EXPECT_EQ(d.transform.position, glm::dvec3(r.fire_hit->point));
  EXPECT_EQ(d.decal.normal, r.fire_hit->normal);
  EXPECT_EQ(d.decal.lifetime, 30.0f);
  EXPECT_EQ(d.decal.size, glm::vec2(0.2f));

  // Held fire: one shot per fire_interval (0.1 s = 6 ticks): 10 in 60 ticks.
  int shots = 1;
  run(p, w, fire, 59, [&](const PlayerController&, const PlayerTickResult& t, int) { shots += t.fired ? 1 : 0; });
  EXPECT_EQ(shots, 10);
  // Shooting the sky: fired, no hit, no event.
  PlayerInput sky = fire;
  sky.look_delta = {0.0f, 1.0f};
  run(p, w, {}, 10);
  const PlayerTickResult miss = p.update(w, sky, kDt);
  EXPECT_TRUE(miss.fired);
  EXPECT_FALSE(miss.fire_hit.has_value());
  raise_player_events(miss, player, events);
  events.advance();
  EXPECT_TRUE(events.current().empty());
}

TEST(Player, UseReachesTwoMetresAndActsOncePerPress) {
  CollisionWorld w;
  add_floor(w);
  const ecs::Entity button{7, 1};
  add_aabb(w, {-1, 0, -3.0f}, {1, 3, -2.9f}, entity_user_id(button));  // 2.9 m ahead
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 5);
  PlayerInput use;
  use.use = true;
  PlayerTickResult r = p.update(w, use, kDt);
  EXPECT_TRUE(r.used);
  EXPECT_FALSE(r.use_hit.has_value()) << "2.9 m is out of reach";
  p.update(w, {}, kDt);
  p.spawn({0.0f, 0.0f, -1.2f});  // 1.7 m from the button
  r = p.update(w, use, kDt);
  ASSERT_TRUE(r.use_hit.has_value());
  EXPECT_NEAR(r.use_hit->distance, 1.7f, 1e-4f);
  EventQueue events;
  raise_player_events(r, ecs::Entity{1, 1}, events);
  events.advance();
  ASSERT_EQ(events.current().size(), 1u);
  EXPECT_EQ(events.current()[0].name, "use");
  EXPECT_EQ(events.current()[0].entity, button);
  // Held: no repeat.
  r = p.update(w, use, kDt);
  EXPECT_FALSE(r.used);
}

TEST(Player, FlashlightTogglesOnEachPress) {
  CollisionWorld w;
  w.build();
  PlayerController p;
  PlayerInput press;
  press.flashlight_toggle = true;
  EXPECT_TRUE(p.update(w, press, kDt).flashlight_toggled);
  EXPECT_TRUE(p.state().flashlight_on);
  EXPECT_FALSE(p.update(w, press, kDt).flashlight_toggled) << "held";
  p.update(w, {}, kDt);
  p.update(w, press, kDt);
  EXPECT_FALSE(p.state().flashlight_on);
}

TEST(Player, SpawnedPartlyInsideAWallIsPushedOutAtOnce) {
  CollisionWorld w;
  add_floor(w);
  add_aabb(w, {-5, 0, -5.2f}, {5, 3, -5}, 2);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, -4.75f});  // 0.1 m into the wall
  ASSERT_TRUE(w.overlap_capsule(p.capsule()));
  const PlayerTickResult r = p.update(w, {}, kDt);
  EXPECT_GT(r.depenetration_pushes, 0u);
  EXPECT_FALSE(w.overlap_capsule(p.capsule()));
  EXPECT_GE(p.state().position.z, -5.0f + 0.35f);
  run(p, w, walk(0.0f, 1.0f), 30);  // and walking back into it stays out
}

TEST(Player, BadInputAndBadTimeStepsAreHarmless) {
  CollisionWorld w;
  add_floor(w);
  w.build();
  PlayerController p;
  p.spawn({0.0f, 0.0f, 0.0f});
  run(p, w, {}, 5);
  const PlayerState rest = p.state();
  for (float dt : {0.0f, -1.0f, std::nanf(""), -INFINITY}) {
    p.update(w, walk(1.0f, 1.0f), dt);
    EXPECT_EQ(p.state().position, rest.position);
    EXPECT_EQ(p.state().tick, rest.tick);
  }
  PlayerInput nan;
  nan.move = {std::nanf(""), INFINITY};
  nan.look_delta = {std::nanf(""), -INFINITY};
  run(p, w, nan, 10);
  EXPECT_TRUE(std::isfinite(p.state().yaw));
  EXPECT_TRUE(std::isfinite(p.state().pitch));
  EXPECT_TRUE(std::isfinite(p.state().position.x));
  // A huge dt is max_dt: the same as one 0.1 s tick.
  PlayerController q = p, r = p;
  q.update(w, walk(0.0f, 1.0f), 1e6f);
  r.update(w, walk(0.0f, 1.0f), p.settings().max_dt);
  EXPECT_EQ(q.state().position, r.state().position);
  p.set_velocity({std::nanf(""), 0.0f, 0.0f});
  p.update(w, {}, kDt);
  EXPECT_TRUE(std::isfinite(p.state().position.x));
  p.spawn({std::nanf(""), 0.0f, 0.0f});
  EXPECT_EQ(p.state().position, glm::vec3(0.0f));
}

}  // namespace
}  // namespace halogen::gameplay
