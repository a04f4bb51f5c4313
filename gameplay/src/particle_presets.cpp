// The particle settings by name (particles.h: set_emitter_field, emitter_preset): what the level
// file's "emitters" and the scripts' emitter API read, and the kinds the game spawns itself.
#include <cmath>
#include <stdexcept>
#include <string>

#include "halogen/gameplay/particles.h"

namespace halogen::gameplay {
namespace {

[[noreturn]] void fail(const std::string& where, std::string_view key, const std::string& why) {
  throw std::invalid_argument(where + ": " + std::string(key) + ": " + why);
}

void need(const std::string& where, std::string_view key, std::span<const double> v, std::size_t n) {
  if (v.size() != n)
    fail(where, key, "expected " + std::to_string(n) + (n == 1 ? " number" : " numbers") + ", got " + std::to_string(v.size()));
}

uint32_t whole(const std::string& where, std::string_view key, std::span<const double> v, double max) {
  need(where, key, v, 1);
  if (!(v[0] >= 0.0 && v[0] <= max) || std::floor(v[0]) != v[0])
    fail(where, key, "expected a whole number in 0.." + std::to_string(static_cast<uint64_t>(max)) + ", got " +
                         std::to_string(v[0]));
  return static_cast<uint32_t>(v[0]);
}

const char* const kSprites[render::kParticleSprites] = {"soft", "smoke", "spark", "flash"};

}  // namespace

bool emitter_field_is_text(std::string_view key) {
  return key == "blend" || key == "sprite" || key == "lit" || key == "collide";
}

void set_emitter_field(ParticleEmitterSettings& s, std::string_view key, std::span<const double> v, std::string_view text,
                       const std::string& where) {
  auto scalar = [&](float& out) {
    need(where, key, v, 1);
    out = static_cast<float>(v[0]);
  };
  auto vector = [&](glm::vec3& out) {
    need(where, key, v, 3);
    out = glm::vec3(float(v[0]), float(v[1]), float(v[2]));
  };
  auto colour = [&](glm::vec4& out) {
    need(where, key, v, 4);
    out = glm::vec4(float(v[0]), float(v[1]), float(v[2]), float(v[3]));
  };
  if (key == "rate") return scalar(s.rate);
  if (key == "burst") return void(s.burst = whole(where, key, v, 1e9));
  if (key == "lifetime") return scalar(s.lifetime);
  if (key == "lifetime_jitter") return scalar(s.lifetime_jitter);
  if (key == "velocity") return vector(s.velocity);
  if (key == "spread") return scalar(s.spread);
  if (key == "speed_jitter") return scalar(s.speed_jitter);
  if (key == "gravity") return vector(s.gravity);
  if (key == "drag") return scalar(s.drag);
  if (key == "size_start") return scalar(s.size_start);
  if (key == "size_end") return scalar(s.size_end);
  if (key == "color_start") return colour(s.color_start);
  if (key == "color_end") return colour(s.color_end);
  if (key == "sprite_frames") return void(s.sprite_frames = whole(where, key, v, render::kParticleSprites));
  if (key == "sun_exposure") return scalar(s.sun_exposure);
  if (key == "softness") return scalar(s.softness);
  if (key == "bounce") return scalar(s.bounce);
  if (key == "friction") return scalar(s.friction);
  if (key == "max_particles") return void(s.max_particles = whole(where, key, v, 1e9));
  if (key == "seed") return void(s.seed = whole(where, key, v, 4294967295.0));
  if (key == "blend") {
    if (text == "alpha") return void(s.blend = ParticleBlend::alpha);
    if (text == "additive") return void(s.blend = ParticleBlend::additive);
    fail(where, key, "expected \"alpha\" or \"additive\", got \"" + std::string(text) + "\"");
  }
  if (key == "sprite") {
    for (uint32_t i = 0; i < render::kParticleSprites; ++i)
      if (text == kSprites[i]) return void(s.sprite = static_cast<render::ParticleSprite>(i));
    fail(where, key, "expected soft, smoke, spark or flash, got \"" + std::string(text) + "\"");
  }
  if (key == "lit" || key == "collide") {
    if (text != "true" && text != "false") fail(where, key, "expected true or false, got \"" + std::string(text) + "\"");
    (key == "lit" ? s.lit : s.collide) = text == "true";
    return;
  }
  fail(where, key, "not a particle emitter setting");
}

ParticleEmitterSettings emitter_preset(std::string_view name, const std::string& where) {
  ParticleEmitterSettings s;
  if (name == "steam" || name == "smoke") {  // rising, spreading, fading puffs
    const bool steam = name == "steam";
    s.rate = steam ? 24.0f : 14.0f;
    s.lifetime = steam ? 2.2f : 4.0f;
    s.lifetime_jitter = 0.3f;
    s.velocity = glm::vec3(0.0f, steam ? 1.6f : 0.7f, 0.0f);
    s.spread = steam ? 0.25f : 0.4f;
    s.speed_jitter = 0.3f;
    s.gravity = glm::vec3(0.0f, steam ? 0.4f : 0.15f, 0.0f);  // buoyant
    s.drag = steam ? 0.8f : 0.5f;
    s.size_start = steam ? 0.3f : 0.5f;
    s.size_end = steam ? 1.4f : 2.2f;
    s.color_start = steam ? glm::vec4(0.85f, 0.87f, 0.9f, 0.45f) : glm::vec4(0.3f, 0.29f, 0.28f, 0.55f);
    s.color_end = steam ? glm::vec4(0.8f, 0.82f, 0.85f, 0.0f) : glm::vec4(0.25f, 0.24f, 0.23f, 0.0f);
    s.sprite = render::ParticleSprite::smoke;
    s.softness = 0.4f;
    s.max_particles = 200;
    return s;
  }
  if (name == "dust") {  // motes drifting in the light
    s.rate = 6.0f;
    s.lifetime = 8.0f;
    s.lifetime_jitter = 0.5f;
    s.velocity = glm::vec3(0.15f, 0.05f, 0.0f);
    s.spread = 3.0f;
    s.speed_jitter = 0.8f;
    s.gravity = glm::vec3(0.0f, -0.01f, 0.0f);
    s.drag = 0.2f;
    s.size_start = s.size_end = 0.04f;
    s.color_start = glm::vec4(0.9f, 0.85f, 0.75f, 0.5f);
    s.color_end = glm::vec4(0.9f, 0.85f, 0.75f, 0.0f);
    s.softness = 0.05f;
    s.max_particles = 80;
    return s;
  }
  if (name == "sparks") {  // an impact: a burst of hot points falling
    s.rate = 0.0f;
    s.burst = 24;
    s.lifetime = 0.5f;
    s.lifetime_jitter = 0.5f;
    s.velocity = glm::vec3(0.0f, 0.0f, 4.0f);  // along the emitter's +Z: the surface's normal
    s.spread = 1.1f;
    s.speed_jitter = 0.7f;
    s.drag = 1.5f;
    s.collide = true;  // they bounce off the floor and the walls
    s.bounce = 0.35f;
    s.friction = 0.4f;
    s.size_start = 0.05f;
    s.size_end = 0.02f;
    s.color_start = glm::vec4(6.0f, 3.5f, 1.2f, 1.0f);
    s.color_end = glm::vec4(2.0f, 0.5f, 0.1f, 1.0f);
    s.blend = ParticleBlend::additive;
    s.sprite = render::ParticleSprite::spark;
    s.lit = false;
    s.softness = 0.0f;
    s.max_particles = 24;
    return s;
  }
  if (name == "muzzle_flash") {  // three ticks of a bright star at the barrel
    s.rate = 0.0f;
    s.burst = 2;
    s.lifetime = 0.05f;
    s.velocity = glm::vec3(0.0f, 0.0f, -0.5f);  // along the weapon's aim (-Z)
    s.spread = 0.2f;
    s.gravity = glm::vec3(0.0f);
    s.size_start = 0.12f;  // at 0.8 m from the eye (the game places it there)
    s.size_end = 0.18f;
    s.color_start = glm::vec4(5.0f, 3.6f, 1.8f, 1.0f);
    s.color_end = glm::vec4(2.5f, 1.2f, 0.4f, 1.0f);
    s.blend = ParticleBlend::additive;
    s.sprite = render::ParticleSprite::flash;
    s.lit = false;
    s.softness = 0.0f;
    s.max_particles = 2;
    return s;
  }
  throw std::invalid_argument(where + ": no particle preset \"" + std::string(name) +
                              "\" (steam, smoke, dust, sparks, muzzle_flash)");
}

}  // namespace halogen::gameplay
