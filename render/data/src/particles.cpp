// See particles.h.
#include "halogen/render/particles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::render {
namespace {

// The light's values as the lighting passes take them (LightList): radius at least 1e-4, a
// spot's axis normalised (straight down when it has none), its inner angle within its outer.
glm::vec3 local_light_at(const LocalLight& light, const glm::vec3& p) {
  const glm::vec3 to_light = light.position - p;
  const float distance = glm::length(to_light);
  float attenuation = encoding::light_attenuation(distance, std::max(light.radius, 1e-4f));
  if (!(attenuation > 0.0f)) return glm::vec3(0.0f);
  if (light.type == LocalLightType::spot) {
    const glm::vec3 l = to_light / std::max(distance, 1e-6f);
    const glm::vec3 axis =
        glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0.0f, -1.0f, 0.0f);
    const float outer = std::clamp(light.outer_angle, 0.0f, 3.14159f);
    attenuation *= encoding::spot_falloff(glm::dot(-l, axis), std::cos(outer),
                                          std::cos(std::clamp(light.inner_angle, 0.0f, outer)));
  }
  return light.color * light.intensity * attenuation;
}

float sprite_coverage(uint32_t sprite, float x, float y, uint32_t tx, uint32_t ty) {
  const float r2 = x * x + y * y;  // x, y in [-1, 1] over the frame
  if (r2 >= 1.0f) return 0.0f;
  const float soft = (1.0f - r2) * (1.0f - r2);
  switch (static_cast<ParticleSprite>(sprite)) {
    case ParticleSprite::soft: return soft;
    case ParticleSprite::smoke: {
      // Value noise on a 8x8 lattice, two octaves, hashed from the lattice point alone.
      auto lattice = [](uint32_t i, uint32_t j) {
        uint32_t h = i * 0x9E3779B1u ^ (j + 0x7F4A7C15u) * 0x85EBCA77u;
        h ^= h >> 15;
        h *= 0x2C1B3C6Du;
        h ^= h >> 12;
        return float(h & 0xFFFF) / 65535.0f;
      };
      auto noise = [&](float u, float v) {
        const float fu = std::floor(u), fv = std::floor(v);
        const float su = u - fu, sv = v - fv;
        const auto i = static_cast<uint32_t>(fu), j = static_cast<uint32_t>(fv);
        const float a = lattice(i, j), b = lattice(i + 1, j), c = lattice(i, j + 1), d = lattice(i + 1, j + 1);
        const float wu = su * su * (3.0f - 2.0f * su), wv = sv * sv * (3.0f - 2.0f * sv);
        return (a * (1.0f - wu) + b * wu) * (1.0f - wv) + (c * (1.0f - wu) + d * wu) * wv;
      };
      const float u = float(tx) / kParticleSpriteSize * 8.0f, v = float(ty) / kParticleSpriteSize * 8.0f;
      const float n = 0.65f * noise(u, v) + 0.35f * noise(2.0f * u + 17.0f, 2.0f * v + 5.0f);
      return soft * std::clamp(0.35f + 0.9f * n, 0.0f, 1.0f);
    }
    case ParticleSprite::spark: return std::exp(-12.0f * r2) * (1.0f - r2);
    case ParticleSprite::flash: {
      const float angle = std::atan2(y, x);
      const float rays = std::pow(std::abs(std::cos(3.0f * angle)), 24.0f);  // six rays
      const float r = std::sqrt(r2);
      return std::clamp(std::exp(-10.0f * r2) + rays * (1.0f - r) * (1.0f - r), 0.0f, 1.0f);
    }
  }
  return 0.0f;
}

}  // namespace

glm::vec3 particle_light(std::span<const LocalLight> lights, const std::array<uint32_t, kTransparentLights>& picked,
                         const glm::vec3& base, const glm::vec3& p) {
  glm::vec3 light = base;
  for (uint32_t index : picked) {
    if (index >= lights.size()) break;  // kNoLight ends the list
    light += local_light_at(lights[index], p);
  }
  return light;
}

void write_particle_quad(ParticleVertex* out, const glm::vec3& centre, float size, const glm::vec3& right,
                         const glm::vec3& up, uint32_t sprite, const std::array<glm::vec4, 4>& premultiplied) {
  const float h = 0.5f * size;
  const float u0 = float(sprite) / kParticleSprites, u1 = float(sprite + 1) / kParticleSprites;
  static constexpr float kSigns[4][2] = {{-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}};
  for (int k = 0; k < 4; ++k) {
    ParticleVertex& v = out[k];
    v.position = centre + (kSigns[k][0] * h) * right + (kSigns[k][1] * h) * up;
    // The image's top row is its first: +up is v = 0.
    v.uv = glm::packUnorm2x16(glm::vec2(kSigns[k][0] < 0.0f ? u0 : u1, kSigns[k][1] < 0.0f ? 1.0f : 0.0f));
    v.color = pack_particle_color(premultiplied[k]);
  }
}

std::array<uint32_t, 2> pack_particle_color(const glm::vec4& c) {
  return {glm::packHalf2x16(glm::vec2(c.r, c.g)), glm::packHalf2x16(glm::vec2(c.b, c.a))};
}

void append_particle_indices(std::vector<uint32_t>& out, uint32_t first_quad, uint32_t quads) {
  out.reserve(out.size() + 6 * std::size_t(quads));
  for (uint32_t q = first_quad; q < first_quad + quads; ++q) {
    const uint32_t v = 4 * q;  // (-,-) (+,-) (-,+) (+,+): counter-clockwise seen from the front
    for (uint32_t i : {v, v + 1, v + 2, v + 2, v + 1, v + 3}) out.push_back(i);
  }
}

HostImage make_particle_atlas() {
  HostImage image;
  image.width = kParticleSprites * kParticleSpriteSize;
  image.height = kParticleSpriteSize;
  image.channels = 4;
  image.type = PixelType::u8;
  image.pixels.resize(std::size_t(image.width) * image.height * 4);
  auto* px = reinterpret_cast<uint8_t*>(image.pixels.data());
  for (uint32_t s = 0; s < kParticleSprites; ++s)
    for (uint32_t ty = 0; ty < kParticleSpriteSize; ++ty)
      for (uint32_t tx = 0; tx < kParticleSpriteSize; ++tx) {
        // Texel centres, with one texel of border outside the unit disc (coverage 0 there).
        const float half = 0.5f * float(kParticleSpriteSize) - 1.0f;
        const float x = (float(tx) + 0.5f - 0.5f * kParticleSpriteSize) / half;
        const float y = (float(ty) + 0.5f - 0.5f * kParticleSpriteSize) / half;
        const float a = sprite_coverage(s, x, y, tx, ty);
        glm::vec3 tint(1.0f);
        if (static_cast<ParticleSprite>(s) == ParticleSprite::flash)
          tint = glm::mix(glm::vec3(1.0f, 0.55f, 0.2f), glm::vec3(1.0f, 0.95f, 0.8f), std::exp(-6.0f * (x * x + y * y)));
        uint8_t* p = px + (std::size_t(ty) * image.width + s * kParticleSpriteSize + tx) * 4;
        for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround(255.0f * std::clamp(tint[c], 0.0f, 1.0f)));
        p[3] = static_cast<uint8_t>(std::lround(255.0f * std::clamp(a, 0.0f, 1.0f)));
      }
  return image;
}

}  // namespace halogen::render
