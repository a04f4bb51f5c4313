// See player.h. One tick, in order: sanitise input, look, crouch/stand, velocity (friction,
// acceleration, gravity, jump), collide-and-slide (with a step-up attempt when a grounded move
// is blocked), ground probe (snapping down steps and ramps while grounded), skin restore, then
// the shot, use and flashlight actions from the eye at the tick's end.
#include "halogen/gameplay/player.h"

#include <algorithm>
#include <cmath>

#include "det_math.h"

namespace halogen::gameplay {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kTwoPi = 6.28318530717959f;

float finite_or_zero(float v) { return std::isfinite(v) ? v : 0.0f; }

float wrap_angle(float a) {
  if (a >= -kPi && a <= kPi) return a;
  return a - kTwoPi * std::floor((a + kPi) / kTwoPi);
}

PlayerInput sanitise(const PlayerInput& raw) {
  PlayerInput in = raw;
  in.move = {std::clamp(finite_or_zero(raw.move.x), -1.0f, 1.0f), std::clamp(finite_or_zero(raw.move.y), -1.0f, 1.0f)};
  const float len2 = glm::dot(in.move, in.move);
  if (len2 > 1.0f) in.move /= std::sqrt(len2);
  in.look_delta = {std::clamp(finite_or_zero(raw.look_delta.x), -kMaxLookPerTick, kMaxLookPerTick),
                   std::clamp(finite_or_zero(raw.look_delta.y), -kMaxLookPerTick, kMaxLookPerTick)};
  return in;
}

float length_xz(const glm::vec3& v) { return std::sqrt(v.x * v.x + v.z * v.z); }

// Removes the part of v going into the plane of n (unit), times `over`.
glm::vec3 clip(const glm::vec3& v, const glm::vec3& n, float over = 1.0f) {
  const float into = glm::dot(v, n);
  return into < 0.0f ? v - n * (into * over) : v;
}

// Motion clipped against a surface keeps a trace (0.1 %) of the part taken away, pointing out:
// exactly tangent motion, rounded, may point into the surface by an ulp and be stopped by it at
// once (Quake's overclip, for the same reason).
constexpr float kOverclip = 1.001f;

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

// ---- free functions ------------------------------------------------------------------------

Capsule player_capsule(const PlayerSettings& s, const glm::vec3& feet, bool crouched) {
  const float height = std::max(crouched ? s.crouch_height : s.stand_height, 2.0f * s.radius);
  return {feet + glm::vec3(0.0f, s.radius, 0.0f), feet + glm::vec3(0.0f, height - s.radius, 0.0f), s.radius};
}

glm::vec3 view_direction(float yaw, float pitch) {
  const detail::SinCos y = detail::det_sincos(yaw), p = detail::det_sincos(pitch);
  return glm::vec3(glm::dvec3(-y.sin * p.cos, p.sin, -y.cos * p.cos));
}

namespace {

// The camera -> world matrix at `eye`, rotated by yaw then pitch.
glm::dmat4 eye_matrix(float yaw, float pitch, const glm::dvec3& eye) {
  const detail::SinCos y = detail::det_sincos(yaw), p = detail::det_sincos(pitch);
  glm::dmat4 m(1.0);
  // The rotation's entries are rounded to float, as the renderer's matrices are.
  auto f = [](double v) { return double(static_cast<float>(v)); };
  m[0] = glm::dvec4(f(y.cos), 0.0, f(-y.sin), 0.0);                   // right
  m[1] = glm::dvec4(f(y.sin * p.sin), f(p.cos), f(y.cos * p.sin), 0.0);  // up
  m[2] = glm::dvec4(f(y.sin * p.cos), f(-p.sin), f(y.cos * p.cos), 0.0);  // back: the view looks down -Z
  m[3] = glm::dvec4(eye, 1.0);
  return m;
}

glm::dvec3 eye_of(const glm::dvec3& feet, double eye_height) { return feet + glm::dvec3(0.0, eye_height, 0.0); }

}  // namespace

glm::dmat4 eye_transform(const PlayerState& st) {
  return eye_matrix(st.yaw, st.pitch, eye_of(glm::dvec3(st.position), st.eye_height));
}

glm::dmat4 interpolate_eye_transform(const PlayerState& previous, const PlayerState& current, float alpha) {
  if (previous.teleports != current.teleports || !(alpha >= 0.0f)) return eye_transform(current);
  const double a = std::min(alpha, 1.0f);
  const glm::dvec3 feet = glm::dvec3(previous.position) + (glm::dvec3(current.position) - glm::dvec3(previous.position)) * a;
  const double eye_height = previous.eye_height + (double(current.eye_height) - double(previous.eye_height)) * a;
  const float pitch = previous.pitch + (current.pitch - previous.pitch) * float(a);
  const float yaw = wrap_angle(previous.yaw + wrap_angle(current.yaw - previous.yaw) * float(a));
  return eye_matrix(yaw, pitch, eye_of(feet, eye_height));
}

void raise_player_events(const PlayerTickResult& result, ecs::Entity player, EventQueue& events) {
  auto raise = [&](const char* name, const RayHit& hit) {
    Event e;
    e.name = name;
    e.entity = entity_from_user_id(hit.user_id);
    e.source = player;
    e.position = hit.point;
    e.normal = hit.normal;
    e.value = hit.distance;
    events.raise(std::move(e));
  };
  if (result.fire_hit) raise("hit", *result.fire_hit);
  if (result.use_hit) raise("use", *result.use_hit);
}

DecalRequest impact_decal(const RayHit& hit, const DecalComponent& prototype) {
  DecalRequest r;
  r.transform.position = hit.point;
  r.decal = prototype;
  r.decal.normal = hit.normal;
  r.decal.age = 0.0f;
  return r;
}

// ---- controller ----------------------------------------------------------------------------

struct PlayerController::Move {
  glm::vec3 position;
  glm::vec3 velocity;
  bool crouched;
  bool blocked = false;  // a grounded move met a surface too steep to walk (a step's riser, a wall)
  glm::vec3 planes[8];
  int plane_count = 0;
};

PlayerController::PlayerController(const PlayerSettings& settings) : settings_(settings) {
  settings_.radius = std::max(settings_.radius, 0.01f);
  settings_.skin = std::clamp(settings_.skin, 1e-4f, settings_.radius * 0.5f);
  settings_.slide_iterations = std::clamp(settings_.slide_iterations, 1, 8);
  settings_.max_dt = std::max(settings_.max_dt, 1e-4f);
  state_.eye_height = settings_.stand_eye_height;
  previous_ = state_;
}

void PlayerController::spawn(const glm::vec3& feet, float yaw, float pitch) {
  const uint32_t teleports = state_.teleports + 1;
  const uint64_t tick = state_.tick;
  state_ = PlayerState{};
  state_.position = finite3(feet) ? glm::clamp(feet, -kMaxCoordinate, kMaxCoordinate) : glm::vec3(0.0f);
  state_.yaw = wrap_angle(finite_or_zero(yaw));
  state_.pitch = std::clamp(finite_or_zero(pitch), -settings_.max_pitch, settings_.max_pitch);
  state_.eye_height = settings_.stand_eye_height;
  state_.teleports = teleports;
  state_.tick = tick;
  previous_ = state_;
}

void PlayerController::set_velocity(const glm::vec3& velocity) {
  state_.velocity = finite3(velocity) ? velocity : glm::vec3(0.0f);
  const float speed = glm::length(state_.velocity);
  if (speed > settings_.max_speed) state_.velocity *= settings_.max_speed / speed;
  if (state_.velocity.y > 0.0f) state_.grounded = false;
}

Capsule PlayerController::capsule() const { return player_capsule(settings_, state_.position, state_.crouched); }
glm::vec3 PlayerController::eye_position() const { return state_.position + glm::vec3(0.0f, state_.eye_height, 0.0f); }
glm::dmat4 PlayerController::eye_transform() const { return gameplay::eye_transform(state_); }

// A surface the feet can stand on: walkable by its normal, or the edge of a walkable face (a
// step's nosing, a ledge): the sweep's normal there points from the edge to the capsule, so
// a short ray just past the contact, away from the capsule, finds the face under it.
bool PlayerController::walkable(const CollisionWorld& world, const SweepHit& hit, glm::vec3& ground_normal) const {
  if (hit.normal.y >= settings_.walkable_slope_cos) {
    ground_normal = hit.normal;
    return true;
  }
  if (hit.normal.y <= 0.0f) return false;
  const float h = length_xz(hit.normal);
  if (!(h > 0.0f)) return false;
  const glm::vec3 away(-hit.normal.x / h, 0.0f, -hit.normal.z / h);
  const glm::vec3 origin = hit.point + away * 0.01f + glm::vec3(0.0f, 0.02f, 0.0f);
  const auto floor = world.raycast(origin, glm::vec3(0.0f, -1.0f, 0.0f), 0.04f);
  if (!floor || floor->normal.y < settings_.walkable_slope_cos) return false;
  ground_normal = floor->normal;
  return true;
}

// Every sweep of the player moves this capsule: the player's grown by the skin. Where it
// touches, the real one is `skin` away; a surface already within the skin blocks only motion
// towards it (CollisionWorld ignores overlaps the motion leaves), so resting on a floor does
// not stop walking along it.
Capsule PlayerController::sweep_shape(const glm::vec3& feet, bool crouched) const {
  Capsule c = player_capsule(settings_, feet, crouched);
  c.radius += settings_.skin;
  return c;
}

// Collide and slide: sweep to the first contact, remove the motion into the surface, go on
// with what is left; a second surface the result would enter clips it to their crease.
void PlayerController::slide(const CollisionWorld& world, Move& m, glm::vec3 displacement, bool grounded) const {
  for (int iter = 0; iter < settings_.slide_iterations; ++iter) {
    const float len = glm::length(displacement);
    if (!(len > 1e-6f)) return;
    const auto hit = world.sweep_capsule(sweep_shape(m.position, m.crouched), displacement);
    if (!hit) {
      m.position += displacement;
      return;
    }
    const glm::vec3 dir = displacement / len;
    glm::vec3 n = hit->normal;
    m.position += dir * hit->distance;
    displacement = dir * (len - hit->distance);
    if (grounded && n.y >= settings_.walkable_slope_cos) {
      // Walkable ground (a ramp, a step's nosing): keep the horizontal motion and go up along
      // it; the velocity is ground-relative and stays as it is. (Not a crease plane: the
      // velocity points into it by design.)
      const float into = glm::dot(displacement, n);
      if (into < 0.0f) displacement.y -= kOverclip * into / n.y;
      continue;
    }
    if (grounded) {
      // On the ground, a surface too steep to walk is a wall: it must not lift the player (a
      // step's nosing neither: it is climbed by the step-up, not by sliding up its contact).
      m.blocked = true;
      const float h = length_xz(n);
      if (h > 1e-3f) n = glm::vec3(n.x / h, 0.0f, n.z / h);
    }
    displacement = clip(displacement, n, kOverclip);
    m.velocity = clip(m.velocity, n);
    for (int p = 0; p < m.plane_count; ++p) {
      const glm::vec3& other = m.planes[p];
      if (glm::dot(displacement, other) >= -1e-6f && glm::dot(m.velocity, other) >= -1e-6f) continue;
      glm::vec3 crease = glm::cross(other, n);
      const float cl = glm::length(crease);
      if (!(cl > 1e-4f)) {
        displacement = glm::vec3(0.0f);
        m.velocity = glm::vec3(0.0f);
        break;
      }
      crease /= cl;
      displacement = crease * glm::dot(crease, displacement);
      m.velocity = crease * glm::dot(crease, m.velocity);
    }
    if (m.plane_count < 8) m.planes[m.plane_count++] = n;
  }
}

// Rounding, grazing slides and acute corners may leave the capsule nearer than half the skin
// to a surface: push it back out to the skin from every surface within the skin together
// (Gauss-Seidel passes over the contacts in triangle order, so a wedge pushes out along its
// opening instead of from one side into the other).
uint32_t PlayerController::restore_skin(const CollisionWorld& world) {
  const float skin = settings_.skin;
  std::vector<Contact>& contacts = contacts_;
  uint32_t pushes = 0;
  for (int iter = 0; iter < 4; ++iter) {
    world.capsule_contacts(capsule(), skin, contacts);
    bool close = false;
    for (const Contact& c : contacts) close = close || -c.depth < 0.5f * skin;
    if (!close) break;
    glm::vec3 push(0.0f);
    for (int pass = 0; pass < 4; ++pass) {
      for (const Contact& c : contacts) {
        const float gap = -c.depth + glm::dot(push, c.normal);
        if (gap < skin) push += c.normal * (skin - gap);
      }
    }
    state_.position += push;
    ++pushes;
  }
  return pushes;
}

PlayerTickResult PlayerController::update(const CollisionWorld& world, const PlayerInput& raw, float dt_raw) {
  PlayerTickResult result;
  previous_ = state_;
  if (!(dt_raw > 0.0f)) return result;
  const float dt = std::min(dt_raw, settings_.max_dt);
  const PlayerInput in = sanitise(raw);
  const PlayerSettings& s = settings_;
  PlayerState& st = state_;
  ++st.tick;

  // Look.
  st.yaw = wrap_angle(st.yaw - in.look_delta.x);
  st.pitch = std::clamp(st.pitch + in.look_delta.y, -s.max_pitch, s.max_pitch);

  result.depenetration_pushes += restore_skin(world);

  // Crouch at once; stand only where the standing capsule fits (the crouched one swept up).
  if (in.crouch) {
    st.crouched = true;
  } else if (st.crouched) {
    const float rise = std::max(s.stand_height - s.crouch_height, 0.0f);
    if (!world.sweep_capsule(sweep_shape(st.position, true), glm::vec3(0.0f, rise, 0.0f))) st.crouched = false;
  }
  const float eye_target = st.crouched ? s.crouch_eye_height : s.stand_eye_height;
  const float eye_step = s.eye_height_speed * dt;
  st.eye_height = st.eye_height < eye_target ? std::min(st.eye_height + eye_step, eye_target)
                                             : std::max(st.eye_height - eye_step, eye_target);

  // Velocity.
  const detail::SinCos yaw = detail::det_sincos(st.yaw);
  const glm::vec3 forward(static_cast<float>(-yaw.sin), 0.0f, static_cast<float>(-yaw.cos));
  const glm::vec3 right(static_cast<float>(yaw.cos), 0.0f, static_cast<float>(-yaw.sin));
  glm::vec3 wish = right * in.move.x + forward * in.move.y;
  const float wish_len = glm::length(wish);
  const float wish_speed = std::min(wish_len, 1.0f) * (st.crouched ? s.crouch_speed : s.walk_speed);
  if (wish_len > 1e-6f) wish /= wish_len;
  glm::vec3& v = st.velocity;
  if (!finite3(v)) v = glm::vec3(0.0f);
  const bool was_grounded = st.grounded;
  auto accelerate = [&](float accel) {
    const float add = wish_speed - glm::dot(v, wish);
    if (add > 0.0f && wish_len > 1e-6f) v += wish * std::min(accel * dt, add);
  };
  if (st.grounded) {
    v.y = 0.0f;
    const float speed = length_xz(v);
    if (speed > 0.0f) {
      const float drop = std::max(speed, s.stop_speed) * s.friction * dt;
      v *= std::max(speed - drop, 0.0f) / speed;
    }
    accelerate(s.ground_accel);
    if (in.jump) {
      v.y = s.jump_speed;
      st.grounded = false;
      result.jumped = true;
    }
  } else {
    accelerate(s.air_accel);
    v.y -= s.gravity * dt;
  }
  const float speed = glm::length(v);
  if (speed > s.max_speed) v *= s.max_speed / speed;

  // Move.
  const bool move_grounded = st.grounded;
  Move a{st.position, v, st.crouched};
  slide(world, a, v * dt, move_grounded);
  if (move_grounded && a.blocked && s.step_height > 0.0f) {
    // Step up: rise, move, settle; kept when it got further and landed on walkable ground.
    Move b{st.position, v, st.crouched};
    const glm::vec3 up(0.0f, s.step_height, 0.0f);
    const auto ceiling = world.sweep_capsule(sweep_shape(b.position, b.crouched), up);
    const float rise = ceiling ? ceiling->distance : s.step_height;
    if (rise > s.skin) {
      b.position.y += rise;
      slide(world, b, glm::vec3(v.x, 0.0f, v.z) * dt, true);
      const auto floor =
          world.sweep_capsule(sweep_shape(b.position, b.crouched), glm::vec3(0.0f, -rise - s.skin, 0.0f));
      glm::vec3 floor_n;
      // (The landing's contact must be within a step of the feet: a taller block's edge is not a step.)
      if (floor && floor->point.y <= st.position.y + s.step_height && walkable(world, *floor, floor_n)) {
        b.position.y -= floor->distance;
        if (length_xz(b.position - st.position) > length_xz(a.position - st.position) + 1e-4f) {
          a.position = b.position;
          a.velocity = glm::vec3(b.velocity.x, 0.0f, b.velocity.z);
          result.stepped_up = true;
        }
      }
    }
  }
  st.position = a.position;
  v = a.velocity;

  // Ground: probe down (as far as a step while grounded, so stairs and ramps are followed).
  st.grounded = false;
  // (A grounded move keeps probing though sliding up a ramp gave it upward velocity.)
  if (!result.jumped && (move_grounded || v.y <= 0.0f)) {
    const float probe = was_grounded ? s.step_height : 2.0f * s.skin;
    const auto floor = world.sweep_capsule(sweep_shape(st.position, st.crouched), glm::vec3(0.0f, -probe, 0.0f));
    glm::vec3 floor_n;
    if (floor && walkable(world, *floor, floor_n)) {
      st.position.y -= floor->distance;
      st.grounded = true;
      st.ground_normal = floor_n;
      v.y = 0.0f;
      result.landed = !was_grounded;
    }
  }
  result.depenetration_pushes += restore_skin(world);

  // Actions, from the eye where the tick leaves it.
  const glm::vec3 eye = eye_position();
  const glm::vec3 look = view_direction(st.yaw, st.pitch);
  st.fire_cooldown = std::max(st.fire_cooldown - dt, 0.0f);
  if (in.fire && st.fire_cooldown <= 1e-6f) {
    result.fired = true;
    result.fire_hit = world.raycast(eye, look, s.fire_range);
    st.fire_cooldown = s.fire_interval;
  }
  if (in.use && !st.use_held) {
    result.used = true;
    result.use_hit = world.raycast(eye, look, s.use_range);
  }
  st.use_held = in.use;
  if (in.flashlight_toggle && !st.flashlight_held) {
    st.flashlight_on = !st.flashlight_on;
    result.flashlight_toggled = true;
  }
  st.flashlight_held = in.flashlight_toggle;
  return result;
}

}  // namespace halogen::gameplay
