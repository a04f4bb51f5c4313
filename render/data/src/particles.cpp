// See particles.h.
#include "halogen/render/particles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "halogen/render/half.h"
#include "halogen/render/shared/gbuffer_encoding.h"

namespace halogen::render {
namespace {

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

ParticleLights prepare_particle_lights(std::span<const LocalLight> lights,
                                       const std::array<uint32_t, kTransparentLights>& picked, const glm::vec3& base) {
  ParticleLights out;
  out.base = base;
  for (uint32_t index : picked) {
    if (index >= lights.size()) break;  // kNoLight ends the list
    // The light's values as the lighting passes take them (LightList).
    const LocalLight& l = lights[index];
    const uint32_t i = out.count++;
    const float radius = std::max(l.radius, 1e-4f);
    out.position[i] = l.position;
    out.color[i] = l.color * l.intensity;
    out.inv_radius2[i] = 1.0f / (radius * radius);
    out.spot[i] = l.type == LocalLightType::spot;
    out.axis[i] = glm::length(l.direction) > 1e-6f ? glm::normalize(l.direction) : glm::vec3(0.0f, -1.0f, 0.0f);
    const float outer = std::clamp(l.outer_angle, 0.0f, 3.14159f);
    out.cos_outer[i] = std::cos(outer);
    out.cos_inner[i] = std::cos(std::clamp(l.inner_angle, 0.0f, outer));
  }
  return out;
}

glm::vec3 particle_light(const ParticleLights& lights, const glm::vec3& p) {
  glm::vec3 light = lights.base;
  for (uint32_t i = 0; i < lights.count; ++i) {
    const glm::vec3 to_light = lights.position[i] - p;
    const float d2 = glm::dot(to_light, to_light);
    // encoding::light_attenuation from the squared distance: (1 - d^2 / r^2)^2, 0 beyond.
    const float x = std::clamp(1.0f - d2 * lights.inv_radius2[i], 0.0f, 1.0f);
    float attenuation = x * x;
    if (!(attenuation > 0.0f)) continue;
    if (lights.spot[i]) {
      const float d = std::sqrt(d2);
      const float cos_angle = -glm::dot(to_light, lights.axis[i]) / std::max(d, 1e-6f);
      attenuation *= encoding::spot_falloff(cos_angle, lights.cos_outer[i], lights.cos_inner[i]);
    }
    light += lights.color[i] * attenuation;
  }
  return light;
}

glm::vec3 particle_light(std::span<const LocalLight> lights, const std::array<uint32_t, kTransparentLights>& picked,
                         const glm::vec3& base, const glm::vec3& p) {
  return particle_light(prepare_particle_lights(lights, picked, base), p);
}

std::array<glm::vec3, 4> particle_ibl_corners(const Sh9& sh, const glm::vec3& right, const glm::vec3& up) {
  Sh9 low = sh;  // bands 0 and 1: the corners' mean is then the constant term exactly
  for (int i = 4; i < kShCoefficients; ++i) low.c[i] = glm::vec3(0.0f);
  std::array<glm::vec3, 4> out;
  for (int k = 0; k < 4; ++k) {  // (-,-) (+,-) (-,+) (+,+), as particle_corners
    const glm::vec3 d = ((k & 1) ? right : -right) + ((k & 2) ? up : -up);
    const float length = glm::length(d);
    // Clamped as the IBL shaders clamp: a ringing SH can dip below zero far from its light.
    out[k] = glm::max(sh_cosine_mean(low, length > 1e-6f ? d / length : glm::vec3(0.0f, 1.0f, 0.0f)), glm::vec3(0.0f));
  }
  return out;
}

std::array<glm::vec3, 4> particle_corners(const glm::vec3& centre, float size, const glm::vec3& right, const glm::vec3& up) {
  const float h = 0.5f * size;
  return {centre - h * right - h * up, centre + h * right - h * up, centre - h * right + h * up,
          centre + h * right + h * up};
}

void write_particle_corners(ParticleVertex* out, const std::array<glm::vec3, 4>& corners, uint32_t sprite,
                            const std::array<glm::vec4, 4>& premultiplied) {
  const float u0 = float(sprite) / kParticleSprites, u1 = float(sprite + 1) / kParticleSprites;
  for (int k = 0; k < 4; ++k) {  // (-,-) (+,-) (-,+) (+,+); the image's top row is its first: +up is v = 0
    out[k].position = corners[k];
    out[k].uv = glm::packUnorm2x16(glm::vec2((k & 1) ? u1 : u0, (k & 2) ? 0.0f : 1.0f));
    out[k].color = pack_particle_color(premultiplied[k]);
  }
}

void write_particle_quad(ParticleVertex* out, const glm::vec3& centre, float size, const glm::vec3& right,
                         const glm::vec3& up, uint32_t sprite, const std::array<glm::vec4, 4>& premultiplied) {
  write_particle_corners(out, particle_corners(centre, size, right, up), sprite, premultiplied);
}

std::array<uint32_t, 2> pack_particle_color(const glm::vec4& c) {
  return {uint32_t(float_to_half(c.r)) | uint32_t(float_to_half(c.g)) << 16, uint32_t(float_to_half(c.b)) | uint32_t(float_to_half(c.a)) << 16};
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
