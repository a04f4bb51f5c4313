// PlayerController: the sandbox's first-person player. A capsule moved by per-tick input
// (PlayerInput, the record a replay stores) against the level's CollisionWorld: mouse look,
// walking with acceleration and friction, gravity, jumping, crouching, collide-and-slide with
// capsule sweeps (never tunnels, whatever the speed), step-up of small steps, ground detection
// with a maximum walkable slope; plus the shot and "use" rays. The sandbox's frame loop runs
// update() at a fixed 60 Hz and renders between ticks with interpolate_eye_transform().
//
// Deterministic: plain float/double arithmetic in a fixed order, no libm trigonometry (the look
// angles use a series of our own), no clock, no threads. The same spawn, world and input
// sequence give bit-identical states on any machine.
//
// Units: metres, seconds, radians; world +Y up. The camera looks down its local -Z.
#pragma once

#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/ecs/entity.h"
#include "halogen/gameplay/collision.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/events.h"

namespace halogen::gameplay {

constexpr float kMaxLookPerTick = 3.14159265358979f;  // radians: half a turn

// One tick of input. Recorded verbatim in replays: trivially copyable, no pointers, explicit
// padding (value-initialise it, PlayerInput{}, and its bytes are all defined).
struct PlayerInput {
  // Walk direction in the view's horizontal frame: x > 0 strafes right, y > 0 walks forward.
  // Each in [-1, 1]; a longer vector is scaled to length 1 (analogue sticks give less).
  glm::vec2 move{0.0f};
  // Mouse look this tick, radians: x > 0 turns right, y > 0 looks up. Clamped to
  // +-kMaxLookPerTick (non-finite values count as 0).
  glm::vec2 look_delta{0.0f};
  bool jump = false;               // held: jumps whenever grounded
  bool crouch = false;             // held: crouched while held (and until there is head room)
  bool fire = false;               // held: fires every PlayerSettings::fire_interval
  bool use = false;                // acts on the tick it goes down
  bool flashlight_toggle = false;  // acts on the tick it goes down
  uint8_t reserved[3] = {0, 0, 0};
};
static_assert(std::is_trivially_copyable_v<PlayerInput> && std::is_standard_layout_v<PlayerInput>);
static_assert(sizeof(PlayerInput) == 24);

struct PlayerSettings {
  float radius = 0.35f;            // capsule radius, m
  float stand_height = 1.8f;       // capsule height, feet to top, m
  float crouch_height = 1.2f;
  float stand_eye_height = 1.65f;  // eye above the feet, m
  float crouch_eye_height = 1.05f;
  float eye_height_speed = 6.0f;   // m/s: how fast the eye follows a crouch or stand
  float walk_speed = 5.0f;         // m/s at full move input
  float crouch_speed = 2.5f;
  float ground_accel = 50.0f;      // m/s^2 towards the wished velocity, on the ground
  float air_accel = 10.0f;         // m/s^2 in the air (air control)
  float friction = 8.0f;           // 1/s: ground speed lost per second, relative
  float stop_speed = 1.5f;         // m/s: below this, friction acts as at this speed (stops crisply)
  float gravity = 18.0f;           // m/s^2
  float jump_speed = 6.0f;         // m/s upwards: a 1.0 m jump with the default gravity
  float max_speed = 300.0f;        // m/s: any larger velocity is scaled down to this
  float walkable_slope_cos = 0.70710678f;  // cos of the steepest walkable slope (45 degrees)
  float step_height = 0.3f;        // m: steps up to this are climbed, and followed down while grounded
  float skin = 0.005f;             // m: the gap kept between the capsule and the level
  float max_pitch = 1.5533430f;    // rad (89 degrees), up and down
  float max_dt = 0.1f;             // s: a longer tick is simulated as this long
  int slide_iterations = 4;        // sweeps per move (each hit surface costs one)
  float fire_range = 200.0f;       // m
  float fire_interval = 0.1f;      // s between shots while fire is held
  float use_range = 2.0f;          // m
};

// Everything the controller carries from tick to tick (a replay's checkpoint).
struct PlayerState {
  glm::vec3 position{0.0f};  // the feet: the bottom of the capsule, m
  glm::vec3 velocity{0.0f};  // m/s
  float yaw = 0.0f;          // rad about +Y, right-handed, in [-pi, pi]; 0 looks down -Z, > 0 turned left
  float pitch = 0.0f;        // rad, > 0 looks up, within +-max_pitch
  float eye_height = 1.65f;  // m above position (follows crouching at eye_height_speed)
  glm::vec3 ground_normal{0.0f, 1.0f, 0.0f};  // of the floor under the feet, when grounded
  float fire_cooldown = 0.0f;  // s until the next shot may go
  bool grounded = false;
  bool crouched = false;
  bool flashlight_on = false;
  bool use_held = false;         // last tick's buttons, for the edges
  bool flashlight_held = false;
  uint32_t teleports = 0;  // bumped by spawn(): interpolation does not blend across it
  uint64_t tick = 0;       // updates run
};

// What a tick produced besides the new state.
struct PlayerTickResult {
  bool fired = false;
  std::optional<RayHit> fire_hit;  // the shot's ray from the eye along the view
  bool used = false;
  std::optional<RayHit> use_hit;   // the use ray (use_range)
  bool flashlight_toggled = false;
  bool jumped = false;
  bool landed = false;
  bool stepped_up = false;
  uint32_t depenetration_pushes = 0;  // skin restored after grazing slides or rounding (diagnostic)
};

class PlayerController {
 public:
  explicit PlayerController(const PlayerSettings& settings = {});

  // Places the feet at `feet`, standing, at rest; the next tick does not interpolate from the old state.
  void spawn(const glm::vec3& feet, float yaw = 0.0f, float pitch = 0.0f);
  void set_velocity(const glm::vec3& velocity);
  // Turns the flashlight on or off without a toggle press (a level reload keeps it as it was).
  void set_flashlight(bool on) { state_.flashlight_on = on; }

  // One fixed tick of `dt` seconds (<= 0 or NaN: nothing happens; more than max_dt: max_dt).
  PlayerTickResult update(const CollisionWorld& world, const PlayerInput& input, float dt);

  const PlayerState& state() const { return state_; }
  const PlayerState& previous_state() const { return previous_; }  // before the last update
  const PlayerSettings& settings() const { return settings_; }
  Capsule capsule() const;
  glm::vec3 eye_position() const;
  glm::dmat4 eye_transform() const;  // camera -> world

 private:
  struct Move;
  Capsule sweep_shape(const glm::vec3& feet, bool crouched) const;
  void slide(const CollisionWorld& world, Move& m, glm::vec3 displacement, bool grounded) const;
  bool walkable(const CollisionWorld& world, const SweepHit& hit, glm::vec3& ground_normal) const;
  uint32_t restore_skin(const CollisionWorld& world);

  PlayerSettings settings_;
  PlayerState state_;
  PlayerState previous_;
  std::vector<Contact> contacts_;  // scratch of restore_skin()
};

// The capsule of a player standing (or crouched) with its feet at `feet`.
Capsule player_capsule(const PlayerSettings& settings, const glm::vec3& feet, bool crouched);
// Unit view direction for the look angles (PlayerState::yaw, pitch).
glm::vec3 view_direction(float yaw, float pitch);
// Camera -> world matrix of a state: at the eye, rotated by yaw then pitch. Double, like the
// ECS's matrices: the eye (feet + eye height) and everything placed from it (the held items,
// the camera between ticks) are composed in double, so they stay in step far from the origin.
glm::dmat4 eye_transform(const PlayerState& state);
// The eye between two ticks for rendering: alpha 0 gives `previous`, 1 gives `current`
// (clamped; NaN gives current). Positions (in double) and pitch are blended linearly, yaw along
// the shorter way round; across a spawn (teleports differ) it is `current`.
glm::dmat4 interpolate_eye_transform(const PlayerState& previous, const PlayerState& current, float alpha);

// Entity ids as CollisionWorld user ids and back (null_entity <-> kNoUserId).
constexpr uint64_t entity_user_id(ecs::Entity e) { return (uint64_t{e.generation} << 32) | e.index; }
constexpr ecs::Entity entity_from_user_id(uint64_t id) {
  return ecs::Entity{static_cast<uint32_t>(id), static_cast<uint32_t>(id >> 32)};
}

// Raises the tick's gameplay events: "hit" for a shot that hit (entity: what it hit, position,
// normal, value: distance) and "use" for a use ray that hit, both with source = player.
void raise_player_events(const PlayerTickResult& result, ecs::Entity player, EventQueue& events);

// A decal request for a shot's impact: a Transform at the hit point and a DecalComponent facing
// the hit normal, other fields from `prototype` (size, depth, material, lifetime).
struct DecalRequest {
  Transform transform;
  DecalComponent decal;
};
DecalRequest impact_decal(const RayHit& hit, const DecalComponent& prototype = {});

}  // namespace halogen::gameplay
