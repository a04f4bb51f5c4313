// Game: the sandbox level running. One simulation tick is one ECS frame (the systems run on the
// job system through the ECS scheduler: Lua scripts, path followers, skeletal animation and
// skinning, decal lifetimes, transforms); the
// display samples the simulation with interpolation between the last two ticks. The caller
// owns time: it passes real frame time in window mode, a fixed frame time in headless runs and
// replays; the simulation only ever sees the fixed tick.
#pragma once

#include <cstdint>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "halogen/ecs/scheduler.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/events.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/collision.h"
#include "halogen/gameplay/job_executor.h"
#include "halogen/gameplay/particles.h"
#include "halogen/gameplay/player.h"
#include "halogen/gameplay/simulation.h"
#include "halogen/render/frame.h"
#include "halogen/sandbox/level.h"
#include "halogen/sandbox/state_hash.h"
#include "halogen/scripts/script_host.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::sandbox {

class Game {
 public:
  Game(Level level, jobs::JobScheduler& jobs, double tick_seconds = gameplay::FixedTimestep::kDefaultTickSeconds);

  // Advances real (or replayed) time; runs the ticks that fall due, each with the input
  // `input_for(tick number)` gives. Must run inside a job.
  uint32_t advance(double frame_seconds, const std::function<gameplay::PlayerInput(uint64_t)>& input_for);
  // Called at the end of every tick (replays hash the state there); empty: nothing.
  void set_after_tick(std::function<void()> after_tick) { after_tick_ = std::move(after_tick); }
  // Exactly one simulation tick: the player moves on `input` (shots spawn decal requests and
  // "hit" events, "use" events, the flashlight), then the systems run. Must run inside a job.
  void tick(const gameplay::PlayerInput& input = {});
  // The frame to draw now (interpolated), for a viewport of `aspect`, `pixel_height` pixels high
  // (which sets the LOD detail; 0: render::kLodReferenceHeight). Must run inside a job.
  void extract(float aspect, render::FrameDescription& frame, float pixel_height = 0.0f);

  // The frame of the last tick exactly: no interpolation, and the previous view (motion vectors)
  // is the previous tick's. Replay frame checks draw this, so a checked frame depends on its
  // tick alone, never on which frames were drawn before it. Must run inside a job.
  void extract_tick(float aspect, render::FrameDescription& frame, float pixel_height = 0.0f);
  // How the frame is extracted (small-object skipping in shadow maps, job grain): the error
  // benchmark extracts reference frames with nothing skipped.
  void set_extraction_settings(const gameplay::ExtractionSettings& settings) { extractor_.set_settings(settings); }
  // Post-processing over the level's (gameplay::FrameExtractor::set_post_override): --post, the overlay.
  std::optional<render::PostProcess>& post_override() { return extractor_.post_override(); }
  // The simulation's state now, as a replay records it (state_hash.h).
  StateHash state_hash() const { return hash_state(*level_.registry, player_.state()); }

  // Puts the player's feet at `feet` looking along (yaw, pitch), at rest (tests, tools).
  void place_player(const glm::vec3& feet, float yaw, float pitch);
  // The player as `state` has them: where they stand and look, their velocity and flashlight
  // (a level reload, level_reload.h, carries them into the new level).
  void resume_player(const gameplay::PlayerState& state);
  const gameplay::ExtractionSettings& extraction_settings() const { return extractor_.settings(); }

  Level& level() { return level_; }
  const Level& level() const { return level_; }
  const gameplay::PlayerController& player() const { return player_; }
  const gameplay::CollisionWorld& collision() const { return collision_; }
  ecs::Entity player_entity() const { return player_entity_; }
  ecs::Entity flashlight() const { return flashlight_; }
  const gameplay::ExtractionStats& extraction_stats() const { return extraction_stats_; }
  const gameplay::ParticleStats& particle_stats() const { return particles_.stats(); }
  gameplay::EventQueue& events() { return events_; }
  scripts::ScriptHost& scripts() { return *scripts_; }
  uint64_t ticks() const { return ticks_; }
  float alpha() const { return clock_.alpha(); }
  double tick_seconds() const { return clock_.tick_seconds(); }

 private:
  void attach_skinned_models();
  void build_collision();
  void spawn_player();
  void place_held_items();
  // A shot's particles: the muzzle flash at the barrel and, where it hit, sparks off the surface
  // (one-shot emitters, destroyed when their particles are gone: remove_spent_emitters).
  void spawn_shot_particles(const gameplay::PlayerTickResult& result);
  void remove_spent_emitters();
  // Both extracts end here: the jobs, the level's ambient and background, the view kept as the
  // next frame's previous one.
  void extract_from(const gameplay::CameraView& camera, render::FrameDescription& frame);

  Level level_;
  jobs::JobScheduler& jobs_;
  std::vector<gameplay::SkinnedModel> skinned_models_;  // point into level_.asset
  std::unique_ptr<gameplay::AnimationSystem> animation_;
  gameplay::SimulationTime sim_time_;
  ecs::Scheduler systems_;
  gameplay::JobExecutor executor_;
  gameplay::FixedTimestep clock_;
  gameplay::ParticleSystem particles_;
  gameplay::FrameExtractor extractor_;
  gameplay::ExtractionStats extraction_stats_;
  gameplay::EventQueue events_;
  std::unique_ptr<scripts::ScriptHost> scripts_;
  gameplay::CollisionWorld collision_;
  gameplay::PlayerController player_;
  ecs::Entity player_entity_ = ecs::null_entity;
  ecs::Entity eye_ = ecs::null_entity;  // the camera's placement: the held items' parent
  ecs::Entity flashlight_ = ecs::null_entity;
  ecs::Entity weapon_ = ecs::null_entity;
  uint64_t ticks_ = 0;
  std::function<void()> after_tick_;
  glm::dmat4 prev_camera_world_{1.0};  // last extracted frame's camera, for motion vectors
  glm::mat4 prev_proj_{1.0f};
  bool has_prev_view_ = false;
};

}  // namespace halogen::sandbox
