// See autopilot.h. Geometry below refers to assets/levels/industrial.json: the courtyard spans
// z 0..18 (spawn at z 12 looking -Z at the hall's door at x 0, z -5.8); the hall z -6..-30; the
// corridor x -12..-9 along the hall's west wall, open to the hall at z -8..-6, -14..-12 and
// -22..-20.
#include "halogen/sandbox/autopilot.h"

#include <algorithm>
#include <cmath>

namespace halogen::sandbox {
namespace {

constexpr float kPi = 3.14159265f;


float wrap(float a) {
  while (a > kPi) a -= 2.0f * kPi;
  while (a < -kPi) a += 2.0f * kPi;
  return a;
}

// The look input that turns `state` towards yaw `target` at most `max_turn` radians this tick.
float turn_towards(const gameplay::PlayerState& state, float target, float max_turn) {
  return std::clamp(wrap(state.yaw - target), -max_turn, max_turn);  // look_delta.x > 0 turns right: yaw falls
}
float yaw_to(const gameplay::PlayerState& state, const glm::vec2& xz) {
  return std::atan2(-(xz.x - state.position.x), -(xz.y - state.position.z));
}
float distance_to(const gameplay::PlayerState& state, const glm::vec2& xz) {
  return glm::length(xz - glm::vec2(state.position.x, state.position.z));
}

// Walks a list of waypoints (x, z): turns towards the next one, walks when roughly facing it,
// and moves on within `reach` of it. Returns false once past the last.
struct Waypoints {
  std::vector<glm::vec2> points;
  float reach = 0.6f;
  std::size_t next = 0;
  bool steer(const gameplay::PlayerState& state, gameplay::PlayerInput& in, float max_turn = 0.08f) {
    while (next < points.size() && distance_to(state, points[next]) < reach) ++next;
    if (next >= points.size()) return false;
    const float target = yaw_to(state, points[next]);
    in.look_delta.x = turn_towards(state, target, max_turn);
    in.move.y = std::abs(wrap(state.yaw - target)) < 0.5f ? 1.0f : 0.2f;
    in.look_delta.y = std::clamp(-state.pitch, -0.02f, 0.02f);  // level the view
    return true;
  }
};

// An autopilot on the industrial level: its frame markers (frame and state checks) and a state
// marker every `state_every` ticks that has none.
Autopilot pilot(std::string name, std::string description, uint64_t ticks, std::function<AutopilotStep()> start,
                std::initializer_list<std::pair<uint64_t, const char*>> frames, uint64_t state_every) {
  std::vector<ReplayMarker> markers;
  for (const auto& [tick, marker] : frames) markers.push_back({tick, uint8_t(kCheckFrame | kCheckState), marker});
  for (uint64_t t = state_every; t <= ticks; t += state_every)
    if (std::none_of(markers.begin(), markers.end(), [&](const ReplayMarker& m) { return m.tick == t; }))
      markers.push_back({t, kCheckState, "state_" + std::to_string(t)});
  std::sort(markers.begin(), markers.end(), [](const ReplayMarker& a, const ReplayMarker& b) { return a.tick < b.tick; });
  return {std::move(name), std::move(description), "levels/industrial.json", ticks, std::move(start), std::move(markers)};
}

// Through the door into the hall with the flashlight on, west along the front wall, down the
// corridor to its far end, back up it and out into the hall by the helmet table.
AutopilotStep corridor_walk_start() {
  Waypoints route;
  route.points = {{0.0f, -4.0f}, {0.0f, -7.0f}, {-10.5f, -7.0f}, {-10.5f, -26.5f}, {-10.5f, -13.0f}, {-6.0f, -13.0f}};
  return [route](uint64_t tick, const gameplay::PlayerState& state) mutable {
    gameplay::PlayerInput in;
    if (tick == 150) in.flashlight_toggle = true;
    if (!route.steer(state, in)) in.look_delta.x = 0.02f;  // done: look round slowly
    return in;
  };
}

// The courtyard: strafing left and right in front of the spray wall while firing bursts at it
// (bullet holes, impact flashes, the spray script's decals), turning to shoot at the container
// and the crates under the sun's cascades, Foxes and drone lights moving about.
gameplay::PlayerInput courtyard_fight_step(uint64_t tick, const gameplay::PlayerState& state) {
  gameplay::PlayerInput in;
  const double s = double(tick) / 60.0;
  auto face = [&](glm::vec2 xz, float max_turn = 0.1f) {
    in.look_delta.x = turn_towards(state, yaw_to(state, xz), max_turn);
    in.look_delta.y = std::clamp(-0.08f - state.pitch, -0.02f, 0.02f);  // slightly down
  };
  if (s < 5.0) {  // the spray wall, strafing
    face({0.0f, 18.0f});
    in.move.x = std::sin(s * 1.7) > 0.0 ? 1.0f : -1.0f;
    in.fire = std::fmod(s, 1.2) < 0.5;
  } else if (s < 9.0) {  // the container on the east, walking at it
    face({11.0f, 8.0f});
    in.move.y = s > 6.0 ? 0.6f : 0.0f;
    in.fire = s > 6.0 && std::fmod(s, 0.9) < 0.4;
  } else if (s < 13.0) {  // the crates on the west, backing away
    face({-11.0f, 9.0f}, 0.12f);
    in.move.y = -0.5f;
    in.fire = s > 10.0 && std::fmod(s, 0.8) < 0.5;
    if (s > 11.0 && s < 11.1) in.jump = true;
  } else {  // back to the wall, a last burst
    face({0.0f, 18.0f}, 0.15f);
    in.fire = s > 14.0;
  }
  return in;
}

// What breaks players and renderers: spinning at the per-tick limit, huge mouse deltas,
// jumping into walls and corners, crouch spam, firing while spinning (every hit spawns an
// impact light that a timer destroys a quarter-second later).
gameplay::PlayerInput stress_step(uint64_t tick, const gameplay::PlayerState& state) {
  gameplay::PlayerInput in;
  const double s = double(tick) / 60.0;
  if (s < 3.0) {  // spin while firing
    in.look_delta = {0.45f, float(0.05 * std::sin(s * 9.0))};
    in.fire = true;
  } else if (s < 6.5) {  // run and jump into the courtyard's west wall
    in.look_delta.x = turn_towards(state, yaw_to(state, {-17.0f, state.position.z}), 0.3f);
    in.move = {0.3f, 1.0f};
    in.jump = std::fmod(s, 0.7) < 0.1;
    in.crouch = std::fmod(s, 1.3) > 1.1;
    in.fire = std::fmod(s, 0.5) < 0.1;
  } else if (s < 8.0) {  // mouse flicks at the clamp, pitch against its limits
    in.look_delta = {tick % 2 ? 3.5f : -2.5f, tick % 3 ? 0.6f : -0.9f};
    in.fire = true;
  } else if (s < 11.5) {  // into the corner of the south and west walls, jumping
    in.look_delta.x = turn_towards(state, yaw_to(state, {-17.0f, 19.0f}), 0.25f);
    in.look_delta.y = std::clamp(-state.pitch, -0.05f, 0.05f);
    in.move = {float(std::sin(s * 5.0)), 1.0f};
    in.jump = true;
    in.fire = std::fmod(s, 0.3) < 0.1;
  } else {  // spin the other way, crouched
    in.look_delta = {-0.6f, 0.0f};
    in.crouch = true;
    in.fire = true;
  }
  return in;
}

}  // namespace

const std::vector<Autopilot>& autopilots() {
  static const std::vector<Autopilot> all = {
      pilot("demo", "README's headless run: courtyard into the hall and back (shots, flashlight, a jump, a crouch)",
            kDemoTicks, [] { return AutopilotStep([](uint64_t tick, const gameplay::PlayerState&) { return demo_autopilot(tick); }); },
            {}, 120),
      pilot("corridor_walk", "courtyard -> hall door -> flashlight on -> the west corridor to its end and back out", 60 * 16,
            corridor_walk_start,
            {{200, "hall_door"}, {450, "corridor"}, {625, "corridor_end"}, {760, "corridor_back"}, {900, "back_in_hall"}}, 60),
      pilot("courtyard_fight", "courtyard: strafing and firing at the spray wall, the container and the crates under the sun",
            60 * 16, [] { return AutopilotStep(courtyard_fight_step); },
            {{240, "spray_wall_burst"}, {460, "container"}, {720, "crates"}, {950, "last_burst"}}, 60),
      pilot("stress", "fast turning, huge mouse deltas, jumping against walls, crouch spam, lights spawned and destroyed by shots",
            60 * 14, [] { return AutopilotStep(stress_step); },
            {{120, "spinning_fire"}, {360, "wall_jump"}, {460, "mouse_flicks"}, {780, "corner"}}, 60),
  };
  return all;
}

const Autopilot* find_autopilot(const std::string& name) {
  for (const Autopilot& a : autopilots())
    if (a.name == name) return &a;
  return nullptr;
}

gameplay::PlayerInput demo_autopilot(uint64_t tick) {
  gameplay::PlayerInput in;
  const double s = double(tick) / 60.0;  // seconds into the demo
  auto between = [&](double a, double b) { return s >= a && s < b; };
  // 0-3 s: walk towards the hall door, glancing left and right.
  if (between(0.0, 3.0)) {
    in.move = {0.0f, 1.0f};
    in.look_delta.x = float(0.004 * std::sin(s * 2.0));
  }
  // 3-4 s: turn round to face the spray wall, fire a burst at it.
  if (between(3.0, 4.0)) in.look_delta.x = float(3.14159265 / 60.0);
  if (between(4.0, 4.6)) in.fire = true;
  // 4.6-5.4 s: turn back, flashlight on.
  if (between(4.6, 5.4)) in.look_delta.x = float(-3.14159265 / 48.0);
  if (tick == uint64_t(5.5 * 60)) in.flashlight_toggle = true;
  // 5.5-10 s: into the hall, a jump on the way, then a crouch.
  if (between(5.5, 10.0)) in.move = {0.0f, 1.0f};
  if (between(6.5, 6.6)) in.jump = true;
  if (between(8.5, 9.5)) in.crouch = true;
  // 10-12 s: look up at the catwalk and around.
  if (between(10.0, 11.0)) {
    in.look_delta = {0.01f, 0.004f};
    in.move = {0.3f, 0.0f};
  }
  if (between(11.0, 12.0)) in.look_delta = {-0.015f, -0.004f};
  return in;
}

}  // namespace halogen::sandbox
