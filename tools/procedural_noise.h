// The noise and shaping functions both procedural texture generators share: the decal textures
// (decal_textures.cpp) and the level's tiling materials (level_textures.cpp).
//
// Deterministic by construction: integer hashing of lattice coordinates, no global random
// state, the same float operations in the same order on every machine. The periodic variants
// wrap their lattice, so a texture made from them tiles without a seam.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "halogen/render/host_image.h"

namespace halogen::tools {

inline float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

// Hermite step from e0 to e1; e0 > e1 gives the falling step.
inline float smoothstep(float e0, float e1, float x) {
  const float t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0f - 2.0f * t);
}

// 1 at 0, 0 from |t| >= 1, smooth at both ends: the profile of every bump and groove.
inline float bump(float t) {
  const float u = 1.0f - t * t;
  return u > 0.0f ? u * u : 0.0f;
}

inline uint32_t hash(uint32_t a, uint32_t b, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B9u ^ (a * 0x85EBCA6Bu + 0x165667B1u) ^ (b * 0xC2B2AE35u + 0x27D4EB2Fu);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}
inline float rand01(uint32_t a, uint32_t b, uint32_t seed) { return float(hash(a, b, seed) >> 8) * (1.0f / 16777216.0f); }

// Value noise in [0, 1] on the integer lattice, smooth between lattice points; with periods
// (lattice cells, > 0) the lattice wraps: noise(x + period_x, y) == noise(x, y), and so in y.
inline float value_noise_wrapped(float x, float y, uint32_t seed, uint32_t period_x, uint32_t period_y) {
  const float fx = std::floor(x), fy = std::floor(y);
  auto wrap = [](int32_t i, uint32_t period) {
    if (period == 0) return uint32_t(i);
    const int32_t p = int32_t(period), m = i % p;
    return uint32_t(m < 0 ? m + p : m);
  };
  const int32_t ix = int32_t(fx), iy = int32_t(fy);
  const uint32_t x0 = wrap(ix, period_x), x1 = wrap(ix + 1, period_x), y0 = wrap(iy, period_y), y1 = wrap(iy + 1, period_y);
  const float tx = x - fx, ty = y - fy;
  const float ux = tx * tx * (3.0f - 2.0f * tx), uy = ty * ty * (3.0f - 2.0f * ty);
  const float a = rand01(x0, y0, seed), b = rand01(x1, y0, seed);
  const float c = rand01(x0, y1, seed), d = rand01(x1, y1, seed);
  return (a + (b - a) * ux) + ((c + (d - c) * ux) - (a + (b - a) * ux)) * uy;
}
inline float value_noise(float x, float y, uint32_t seed) { return value_noise_wrapped(x, y, seed, 0, 0); }

// Fractal sum of value noise, normalised to [0, 1]. Octaves step by 2.03 so their lattices
// never line up (the decals, which need not tile).
inline float fbm(float x, float y, uint32_t seed, int octaves = 4) {
  float sum = 0.0f, amp = 0.5f, norm = 0.0f;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(x, y, seed + uint32_t(o) * 101u);
    norm += amp;
    x *= 2.03f;
    y *= 2.03f;
    amp *= 0.5f;
  }
  return sum / norm;
}

// The tiling fractal sum: (u, v) in [0, 1) across the tile, `cells_u` x `cells_v` lattice cells
// across it at the first octave (more along one axis stretches the noise: wood grain, brushed
// metal), each further octave twice as many, so every octave wraps at the tile's edge.
inline float tiling_fbm(float u, float v, uint32_t cells_u, uint32_t cells_v, uint32_t seed, int octaves = 4) {
  float sum = 0.0f, amp = 0.5f, norm = 0.0f;
  uint32_t cu = std::max(cells_u, 1u), cv = std::max(cells_v, 1u);
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise_wrapped(u * float(cu), v * float(cv), seed + uint32_t(o) * 101u, cu, cv);
    norm += amp;
    cu *= 2;
    cv *= 2;
    amp *= 0.5f;
  }
  return sum / norm;
}

inline uint8_t to_byte(float v) { return uint8_t(std::lround(clamp01(v) * 255.0f)); }

// An RGBA8 image of width x height, all zero.
inline render::HostImage blank_rgba8(uint32_t width, uint32_t height) {
  render::HostImage image;
  image.width = width;
  image.height = height;
  image.channels = 4;
  image.type = render::PixelType::u8;
  image.pixels.resize(std::size_t(width) * height * 4);
  return image;
}

// A height field (texels of relief, row-major, row 0 at the top) into a tangent-space normal
// map: RGBA8, n * 0.5 + 0.5, +X towards increasing column, +Y towards row 0 (glTF's green up).
// Central differences; `wrap` reads across the edges (tiling textures), else clamps to them. A
// flat neighbourhood gives (128, 128, 255) exactly.
inline render::HostImage normal_map_from_height(const std::vector<float>& h, uint32_t width, uint32_t height, bool wrap) {
  const int w = int(width), ht = int(height);
  const auto at = [&](int x, int y) {
    if (wrap) {
      x = (x % w + w) % w;
      y = (y % ht + ht) % ht;
    } else {
      x = std::clamp(x, 0, w - 1);
      y = std::clamp(y, 0, ht - 1);
    }
    return h[std::size_t(y) * std::size_t(w) + std::size_t(x)];
  };
  render::HostImage image = blank_rgba8(width, height);
  for (int y = 0; y < ht; ++y)
    for (int x = 0; x < w; ++x) {
      const float dx = (at(x + 1, y) - at(x - 1, y)) * 0.5f;  // dh / dcolumn
      const float dy = (at(x, y + 1) - at(x, y - 1)) * 0.5f;  // dh / drow = -dh / dup
      float nx = -dx, ny = dy, nz = 1.0f;
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      nx /= len;
      ny /= len;
      nz /= len;
      std::byte* p = image.pixels.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4;
      p[0] = std::byte{to_byte(nx * 0.5f + 0.5f)};
      p[1] = std::byte{to_byte(ny * 0.5f + 0.5f)};
      p[2] = std::byte{to_byte(nz * 0.5f + 0.5f)};
      p[3] = std::byte{255};
    }
  return image;
}

}  // namespace halogen::tools
