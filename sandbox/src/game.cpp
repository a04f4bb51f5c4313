// See game.h.
#include "halogen/sandbox/game.h"

#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/decals.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/path_follower.h"
#include "halogen/gameplay/transform_system.h"

namespace halogen::sandbox {
namespace {

// Where the player holds the flashlight and the weapon, in the eye's space (metres).
constexpr glm::dvec3 kFlashlightOffset{0.15, -0.12, -0.1};
constexpr glm::dvec3 kWeaponOffset{0.15, -0.14, -0.46};

}  // namespace

Game::Game(Level level, jobs::JobScheduler& jobs, double tick_seconds)
    : level_(std::move(level)), jobs_(jobs), executor_(jobs), clock_(tick_seconds) {
  const auto dt = static_cast<float>(tick_seconds);
  sim_time_.dt = dt;
  attach_skinned_models();
  build_collision();
  particles_.set_collision(&collision_);  // sparks bounce off the level
  extractor_.set_primitive_bounds(render::primitive_bounds(level_.asset));  // transparent_per_primitive
  extractor_.set_ambient(level_.ambient);  // what the IBL blends toward where no probe reaches
  extractor_.set_lightmaps(level_.lightmap_bindings);
  spawn_player();
  scripts::ScriptConfig script_config;
  script_config.level_seed = level_.seed;
  script_config.root = level_.script_root;
  script_config.decal_kinds = static_cast<uint32_t>(level_.decals.kinds.size());
  scripts_ = std::make_unique<scripts::ScriptHost>(*level_.registry, events_, script_config);
  scripts_->set_step(tick_seconds);
  for (const ScriptAttachment& a : level_.scripts) {
    if (ecs::is_null(a.entity))
      scripts_->add_level_script(a.path, a.params);
    else
      level_.registry->emplace<scripts::ScriptComponent>(a.entity, scripts::ScriptComponent{a.path, a.params});
  }
  // Registration order is the order of conflicting systems: scripts and movers before
  // transforms.
  scripts::add_script_system(systems_, *scripts_);
  // The scripts' spawns, destroys and links (halogen.attach) land before anything else runs, so
  // the transforms compose them in the same tick.
  systems_.add_sync_point();
  gameplay::add_path_follower_system(systems_, dt);
  animation_->add_to(systems_, jobs_, sim_time_);
  gameplay::add_decal_system(systems_, dt);
  gameplay::add_transform_system(systems_);
  particles_.add_to(systems_, jobs_, dt);  // after the transforms: emitters move with this tick's
  // The held items were placed after the level's transforms were composed: compose them now, so
  // a frame drawn before the first tick shows them where the player holds them.
  gameplay::update_world_transforms(*level_.registry);
}

// Every skinned instance becomes a SkinnedMesh; the level's "animation" extras pick its clip
// by name among the clips that drive its skin's joints (a merged level holds each model's).
void Game::attach_skinned_models() {
  const render::SceneAsset& asset = level_.asset;
  ecs::Registry& r = *level_.registry;
  std::vector<int32_t> model_of_instance(asset.instances.size(), -1);
  for (uint32_t i = 0; i < asset.instances.size() && i < level_.instance_entities.size(); ++i) {
    if (asset.instances[i].skin < 0) continue;
    model_of_instance[i] = static_cast<int32_t>(skinned_models_.size());
    skinned_models_.push_back(gameplay::make_skinned_model(asset, i));
    r.emplace<gameplay::SkinnedMesh>(level_.instance_entities[i],
                                     gameplay::SkinnedMesh{static_cast<uint32_t>(model_of_instance[i])});
  }
  animation_ = std::make_unique<gameplay::AnimationSystem>(skinned_models_);
  for (const AnimationAttachment& a : level_.animations) {
    const gameplay::SkinnedMesh* mesh = r.try_get<gameplay::SkinnedMesh>(a.entity);
    if (!mesh) throw std::runtime_error("level '" + level_.source + "': animation '" + a.clip + "' on an unskinned model");
    const render::SkinAsset& skin = asset.skins.at(skinned_models_.at(mesh->model).skin);
    int32_t clip = -1;
    for (std::size_t c = 0; c < asset.animations.size() && clip < 0; ++c) {
      const render::AnimationAsset& anim = asset.animations[c];
      if (anim.name != a.clip || anim.channels.empty()) continue;
      for (uint32_t joint : skin.joints)
        if (joint == anim.channels[0].node) clip = static_cast<int32_t>(c);
    }
    if (clip < 0) throw std::runtime_error("level '" + level_.source + "': no animation '" + a.clip + "' for its model");
    gameplay::Animator animator;
    animator.clip = static_cast<uint32_t>(clip);
    r.emplace<gameplay::Animator>(a.entity, animator);
  }
}

// The level's static geometry: every mesh instance that no path moves and no skeleton bends,
// each with its entity as user id (hits and "use" name the entity).
void Game::build_collision() {
  const ecs::Registry& r = *level_.registry;
  for (uint32_t i = 0; i < level_.asset.instances.size() && i < level_.instance_entities.size(); ++i) {
    const ecs::Entity e = level_.instance_entities[i];
    if (r.has<gameplay::PathFollower>(e) || r.has<gameplay::SkinnedMesh>(e)) continue;
    collision_.add_scene_instance(level_.asset, i, gameplay::entity_user_id(e));
  }
  collision_.build();
}

void Game::spawn_player() {
  ecs::Registry& r = *level_.registry;
  player_.spawn(level_.player.position, level_.player.yaw, level_.player.pitch);
  player_entity_ = r.create();
  r.emplace<gameplay::NameComponent>(player_entity_, gameplay::NameComponent{"player"});
  // The eye: the camera's placement each tick; what the player holds hangs under it
  // (gameplay::Parent), so the transform system carries it along in the same tick.
  eye_ = r.create();
  r.emplace<gameplay::NameComponent>(eye_, gameplay::NameComponent{"eye"});
  r.emplace<gameplay::Transform>(eye_);
  r.emplace<gameplay::WorldTransform>(eye_);
  auto held = [&](const char* name, const glm::dvec3& offset) {
    const ecs::Entity e = r.create();
    r.emplace<gameplay::NameComponent>(e, gameplay::NameComponent{name});
    r.emplace<gameplay::Transform>(e, gameplay::Transform{offset});
    r.emplace<gameplay::WorldTransform>(e);
    r.emplace<gameplay::Parent>(e, gameplay::Parent{eye_});
    return e;
  };
  // The flashlight: a shadowed spot a little below and right of the eye, off until toggled.
  flashlight_ = held("flashlight", kFlashlightOffset);
  gameplay::LightComponent light;
  light.light.type = render::LocalLightType::spot;
  light.light.radius = 18.0f;
  light.light.outer_angle = 0.42f;
  light.light.inner_angle = 0.28f;
  light.light.color = glm::vec3(1.0f, 0.96f, 0.88f);
  light.light.intensity = 2.2f;
  light.light.cast_shadows = true;
  light.light.min_marked_angular_size = 0.0f;
  light.enabled = false;
  r.emplace<gameplay::LightComponent>(flashlight_, light);
  // The weapon, held low on the right.
  weapon_ = held("weapon", kWeaponOffset);
  if (level_.player.enabled) {
    r.emplace<gameplay::MeshRenderer>(weapon_, gameplay::MeshRenderer{level_.weapon_tree, false});
    r.emplace<gameplay::WeaponViewModel>(weapon_, gameplay::WeaponViewModel{0.9f});  // its own, narrower FOV
  }
  place_held_items();
}

// The eye follows the player; the held items follow the eye (their Parent).
void Game::place_held_items() {
  // Composed in double, like the eye: at 100 km a float would round the held items' offsets
  // from the camera to 8 mm, and the view-model would shake. try_write: scripts cannot destroy
  // the eye (scripts::ScriptDestroyable), but the engine never dies because an entity it refers
  // to is gone.
  ecs::Registry& r = *level_.registry;
  if (gameplay::Transform* t = r.try_write<gameplay::Transform>(eye_)) *t = gameplay::transform_from(player_.eye_transform());
  // Where the game holds them, whatever a script wrote into their Transforms.
  for (auto [e, offset] : {std::pair{flashlight_, kFlashlightOffset}, std::pair{weapon_, kWeaponOffset}})
    if (const gameplay::Transform* t = r.try_get<gameplay::Transform>(e);
        t && (t->position != offset || t->rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f) || t->scale != glm::vec3(1.0f)))
      r.write<gameplay::Transform>(e) = gameplay::Transform{offset};
}

void Game::place_player(const glm::vec3& feet, float yaw, float pitch) {
  player_.spawn(feet, yaw, pitch);
  place_held_items();
}

void Game::resume_player(const gameplay::PlayerState& state) {
  player_.spawn(state.position, state.yaw, state.pitch);
  player_.set_velocity(state.velocity);
  player_.set_flashlight(state.flashlight_on);
  if (gameplay::LightComponent* l = level_.registry->try_write<gameplay::LightComponent>(flashlight_))
    l->enabled = state.flashlight_on;
  place_held_items();
}

uint32_t Game::advance(double frame_seconds, const std::function<gameplay::PlayerInput(uint64_t)>& input_for) {
  const uint32_t n = clock_.advance(frame_seconds);
  for (uint32_t i = 0; i < n; ++i) tick(input_for ? input_for(ticks_) : gameplay::PlayerInput{});
  return n;
}

void Game::tick(const gameplay::PlayerInput& input) {
  events_.advance();
  ecs::Registry& r = *level_.registry;
  const gameplay::PlayerTickResult result = player_.update(collision_, input, sim_time_.dt);
  gameplay::raise_player_events(result, player_entity_, events_);
  if (result.fire_hit && !level_.decals.kinds.empty()) {  // the impact: a decal that lives 20 s
    gameplay::DecalComponent prototype;
    prototype.size = glm::vec2(0.25f);
    prototype.lifetime = 20.0f;
    prototype.material = level_.impact_decal;
    const gameplay::DecalRequest d = gameplay::impact_decal(*result.fire_hit, prototype);
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, d.transform);
    r.emplace<gameplay::DecalComponent>(e, d.decal);
  }
  if (result.fired) spawn_shot_particles(result);
  if (result.flashlight_toggled)
    if (gameplay::LightComponent* l = r.try_write<gameplay::LightComponent>(flashlight_))
      l->enabled = player_.state().flashlight_on;
  if (level_.player.enabled) place_held_items();
  systems_.run_frame(*level_.registry, executor_);
  remove_spent_emitters();
  level_.registry->advance_frame();
  ++ticks_;
  if (after_tick_) after_tick_();
}

void Game::spawn_shot_particles(const gameplay::PlayerTickResult& result) {
  ecs::Registry& r = *level_.registry;
  // Seeded by the tick and the kind: a new pattern every shot, the same in every replay of it.
  // `at` is relative to `parent` (null: the world's).
  auto spawn = [&](const char* preset, const glm::dmat4& at, uint32_t kind, ecs::Entity parent = ecs::null_entity) {
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, gameplay::transform_from(at));
    gameplay::WorldTransform w;
    w.world = w.prev_world = parent == eye_ ? player_.eye_transform() * at : at;
    r.emplace<gameplay::WorldTransform>(e, w);
    if (!ecs::is_null(parent)) r.emplace<gameplay::Parent>(e, gameplay::Parent{parent});
    gameplay::ParticleEmitterComponent emitter;
    emitter.settings = gameplay::emitter_preset(preset, "the shot's particles");
    emitter.settings.seed = static_cast<uint32_t>(ticks_ * 2 + kind);
    emitter.expires = true;
    r.emplace<gameplay::ParticleEmitterComponent>(e, emitter);
  };
  // Just past the barrel of the held weapon, on screen: the view-model is drawn with its own
  // field of view, so the flash goes on the world's ray through the point past its barrel's tip
  // (kWeaponOffset and the placeholder's half length: the barrel ends 0.59 m ahead of the
  // eye), 0.8 m out. The view-model is
  // drawn in front of every particle and hides the flash's part over it.
  if (level_.player.enabled) {
    const gameplay::WeaponViewModel* w = level_.registry->try_get<gameplay::WeaponViewModel>(weapon_);
    const double world_fov = level_.camera.yfov, weapon_fov = w && w->yfov > 0.0f ? w->yfov : world_fov;
    const double k = std::tan(0.5 * world_fov) / std::tan(0.5 * weapon_fov), depth = 0.8;
    const glm::dvec3 past_tip(0.15, -0.14, -0.65);  // in the weapon's view space
    const glm::dvec3 at(past_tip.x / -past_tip.z * k * depth, past_tip.y / -past_tip.z * k * depth, -depth);
    spawn("muzzle_flash", glm::translate(glm::dmat4(1.0), at), 0, eye_);  // it follows the eye
  }
  if (result.fire_hit) {
    const glm::vec3 n = result.fire_hit->normal;
    const glm::dmat4 at = glm::translate(glm::dmat4(1.0), glm::dvec3(result.fire_hit->point + 0.02f * n)) *
                          glm::dmat4(glm::mat4_cast(glm::rotation(glm::vec3(0.0f, 0.0f, 1.0f), n)));
    spawn("sparks", at, 1);
  }
}

void Game::remove_spent_emitters() {
  ecs::Registry& r = *level_.registry;
  std::vector<ecs::Entity> spent;
  r.view<const gameplay::ParticleEmitterComponent>().each([&](ecs::Entity e, const gameplay::ParticleEmitterComponent& p) {
    if (p.expires && p.started && p.particles.empty() && (!p.emitting || p.settings.rate <= 0.0f)) spent.push_back(e);
  });
  for (const ecs::Entity e : spent) r.destroy(e);
}

void Game::extract(float aspect, render::FrameDescription& frame, float pixel_height) {
  gameplay::CameraView camera = level_.camera;
  camera.pixel_height = pixel_height;
  if (level_.player.enabled)
    camera.world = gameplay::interpolate_eye_transform(player_.previous_state(), player_.state(), clock_.alpha());
  camera.aspect = aspect;
  camera.tick_alpha = clock_.alpha();
  camera.has_prev = has_prev_view_;
  camera.prev_world = prev_camera_world_;
  camera.prev_proj = prev_proj_;
  extract_from(camera, frame);
}

void Game::extract_tick(float aspect, render::FrameDescription& frame, float pixel_height) {
  gameplay::CameraView camera = level_.camera;
  camera.pixel_height = pixel_height;
  camera.lod_hysteresis = false;  // the frame depends on its tick alone
  camera.aspect = aspect;
  camera.tick_alpha = 1.0f;
  if (level_.player.enabled) {
    camera.world = gameplay::eye_transform(player_.state());
    camera.prev_world = gameplay::eye_transform(player_.previous_state());
    camera.prev_proj = render::perspective(camera.yfov, aspect, camera.znear, camera.zfar);
    camera.has_prev = true;
  }
  extract_from(camera, frame);
}

void Game::extract_from(const gameplay::CameraView& camera, render::FrameDescription& frame) {
  extractor_.extract(jobs_, *level_.registry, level_.trees, camera, frame, extraction_stats_);
  frame.ambient = level_.ambient;
  frame.background = level_.background;
  prev_camera_world_ = camera.world;
  prev_proj_ = frame.view.proj;
  has_prev_view_ = true;
}

}  // namespace halogen::sandbox
