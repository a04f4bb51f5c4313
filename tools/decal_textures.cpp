// See decal_textures.h. Each kind is a function of the pixel centre: coverage from signed
// distances (antialiased by clamping distance + 0.5), colour from a few flat tones and hash
// noise, and for the kinds with a normal map a height field (in texels) that is exactly zero
// away from the relief.
#include "decal_textures.h"

#include "procedural_noise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

namespace halogen::tools {
namespace {

constexpr int kN = int(kDecalTextureSize);
constexpr float kPi = 3.14159265358979f;

struct Vec2 {
  float x, y;
};
Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(Vec2 a, float s) { return {a.x * s, a.y * s}; }
float dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
float length(Vec2 a) { return std::sqrt(dot(a, a)); }

struct Rgb {
  float r, g, b;
};
Rgb mix(Rgb a, Rgb b, float t) { return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t}; }
Rgb scale(Rgb c, float s) { return {c.r * s, c.g * s, c.b * s}; }

// Noise around a circle (no seam at angle 0 / 2 pi): `freq` lattice cells per radian-ish.
float angular_noise(float angle, float freq, uint32_t seed) {
  return fbm(10.0f + std::cos(angle) * freq, 10.0f + std::sin(angle) * freq, seed, 3);
}

float segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const float t = std::clamp(dot(p - a, ab) / std::max(dot(ab, ab), 1e-12f), 0.0f, 1.0f);
  return length(p - (a + ab * t));
}

render::HostImage blank() { return blank_rgba8(kDecalTextureSize, kDecalTextureSize); }

struct Texel {
  Rgb colour;
  float alpha;
};

// Runs `shade` on every pixel centre (x + 0.5, y + 0.5), row 0 at the top.
render::HostImage albedo_image(const std::function<Texel(Vec2)>& shade) {
  render::HostImage image = blank();
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      const Texel t = shade({float(x) + 0.5f, float(y) + 0.5f});
      std::byte* p = image.pixels.data() + (std::size_t(y) * kN + x) * 4;
      p[0] = std::byte{to_byte(t.colour.r)};
      p[1] = std::byte{to_byte(t.colour.g)};
      p[2] = std::byte{to_byte(t.colour.b)};
      p[3] = std::byte{to_byte(t.alpha)};
    }
  return image;
}

// Height in texels -> tangent-space normal map (conventions in decal_textures.h), clamped at
// the border: the decals do not tile.
render::HostImage normal_image(const std::function<float(Vec2)>& height) {
  std::vector<float> h(std::size_t(kN) * kN);
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) h[std::size_t(y) * kN + x] = height({float(x) + 0.5f, float(y) + 0.5f});
  return normal_map_from_height(h, kDecalTextureSize, kDecalTextureSize, false);
}

// Polylines with a half width per segment: cracks of the bullet hole and of the crack kind.
struct Segment {
  Vec2 a, b;
  float half_width;
};
struct Nearest {
  float coverage = 0.0f;  // antialiased line coverage
  float groove = 0.0f;    // 0..1 groove profile (compact: exactly 0 away from every line)
  float halo = 0.0f;      // soft falloff a few texels around the line
};
Nearest nearest_line(const std::vector<Segment>& lines, Vec2 p, float groove_extra, float halo_extra) {
  Nearest n;
  for (const Segment& s : lines) {
    const float d = segment_distance(p, s.a, s.b);
    if (d > s.half_width + std::max(groove_extra, halo_extra * 3.0f) + 1.0f) continue;
    n.coverage = std::max(n.coverage, clamp01(s.half_width + 0.5f - d) * clamp01(s.half_width * 2.0f));
    n.groove = std::max(n.groove, bump(d / (s.half_width + groove_extra)) * std::min(1.0f, s.half_width / 1.2f));
    const float hd = std::max(d - s.half_width, 0.0f) / halo_extra;
    n.halo = std::max(n.halo, bump(hd / 3.0f) * clamp01(s.half_width * 2.0f));
  }
  return n;
}

// A wandering crack from `p` heading `angle`, thinning towards its tip, forking now and then;
// stops `margin` texels short of the image border so the decal's edges stay empty.
void grow_crack(std::vector<Segment>& out, Vec2 p, float angle, float length, float half_width, int depth,
                uint32_t seed, float margin, float wander, float fork_chance) {
  const float step = 3.0f;
  const int steps = std::max(1, int(length / step));
  for (int i = 0; i < steps; ++i) {
    angle += (rand01(uint32_t(i), 1, seed) - 0.5f) * wander;
    const Vec2 q = p + Vec2{std::cos(angle), std::sin(angle)} * step;
    const float border = std::min({q.x, q.y, float(kN) - q.x, float(kN) - q.y}) - margin;
    const float w = half_width * (1.0f - 0.75f * float(i) / float(steps)) * clamp01(border / 20.0f);
    if (w < 0.2f) break;
    out.push_back({p, q, w});
    if (depth < 3 && rand01(uint32_t(i), 2, seed) < fork_chance) {
      const float side = rand01(uint32_t(i), 3, seed) < 0.5f ? -1.0f : 1.0f;
      grow_crack(out, q, angle + side * (0.35f + 0.6f * rand01(uint32_t(i), 4, seed)),
                 (length - float(i) * step) * (0.3f + 0.35f * rand01(uint32_t(i), 5, seed)), w * 0.7f, depth + 1,
                 hash(uint32_t(i), 6, seed), margin, wander, fork_chance * 0.8f);
    }
    p = q;
  }
}

// --- bullet_hole: a punched hole, a scorched ring, radial cracks, soot fading out ---------------

struct BulletHole {
  static constexpr Vec2 kCentre{128.0f, 128.0f};
  std::vector<Segment> cracks;

  BulletHole() {
    const int count = 9;
    for (int i = 0; i < count; ++i) {
      const float angle = 2.0f * kPi * (float(i) + 0.7f * rand01(uint32_t(i), 0, 21)) / float(count);
      const Vec2 start = kCentre + Vec2{std::cos(angle), std::sin(angle)} * 12.0f;
      grow_crack(cracks, start, angle, 40.0f + 45.0f * rand01(uint32_t(i), 1, 21), 1.3f, 2, hash(uint32_t(i), 2, 21),
                 24.0f, 0.35f, 0.05f);
    }
  }
  static float hole_radius(float angle) { return 11.0f + 6.0f * angular_noise(angle, 2.5f, 11); }

  Texel albedo(Vec2 p) const {
    const Vec2 d = p - kCentre;
    const float r = length(d), angle = std::atan2(d.y, d.x);
    const float hole = clamp01(hole_radius(angle) + 0.5f - r);
    const float scorch_r = 30.0f + 14.0f * angular_noise(angle, 3.0f, 12);
    const float scorch = smoothstep(scorch_r + 10.0f, scorch_r - 12.0f, r);
    const float streaks = 0.6f + 0.4f * angular_noise(angle, 9.0f, 14);
    const float soot = smoothstep(100.0f, 28.0f, r) * (0.45f + 0.55f * fbm(p.x / 14.0f, p.y / 14.0f, 13)) * streaks;
    const Nearest c = nearest_line(cracks, p, 1.5f, 1.0f);

    Rgb colour{0.17f, 0.155f, 0.14f};  // soot
    colour = mix(colour, Rgb{0.075f, 0.065f, 0.055f}, scorch);
    colour = mix(colour, Rgb{0.05f, 0.045f, 0.04f}, c.coverage);
    colour = mix(colour, Rgb{0.012f, 0.01f, 0.008f}, hole);
    const float alpha = std::max({soot * 0.85f, scorch * 0.95f, c.coverage * 0.9f, c.halo * 0.25f, hole});
    return {colour, alpha};
  }
  // The hole is a pit, the metal or plaster thrown up around it a rim, the cracks grooves.
  float height(Vec2 p) const {
    const Vec2 d = p - kCentre;
    const float r = length(d), angle = std::atan2(d.y, d.x);
    const float hr = hole_radius(angle);
    const float pit = -7.0f * smoothstep(hr + 2.5f, hr - 2.5f, r);
    const float rim = 4.0f * (0.7f + 0.3f * angular_noise(angle, 5.0f, 15)) * bump((r - (hr + 6.0f)) / 9.0f);
    const float groove = -1.6f * nearest_line(cracks, p, 1.5f, 1.0f).groove;
    return std::min(pit + rim, groove + rim);
  }
};

// --- poster: a printed sheet, header with blocky title, a picture, lines of text, torn foot -----

struct Poster {
  static constexpr float kLeft = 44.0f, kRight = 212.0f, kTop = 22.0f, kBottom = 234.0f;
  static constexpr Rgb kPaper{0.88f, 0.85f, 0.78f};

  // Signed distance (texels, > 0 inside) to the sheet's outline; sets `torn` near the ragged foot.
  static float outline(Vec2 p, bool& torn) {
    const float left = kLeft + 0.8f * (value_noise(p.y / 9.0f, 0.5f, 31) - 0.5f);
    const float right = kRight + 0.8f * (value_noise(p.y / 9.0f, 1.5f, 31) - 0.5f);
    const float top = kTop + 0.8f * (value_noise(p.x / 9.0f, 2.5f, 31) - 0.5f);
    // The foot was torn off unevenly: jagged fibres everywhere, a bite out towards the right.
    const float notch = 16.0f * bump((p.x - 172.0f) / 30.0f) * (0.6f + 0.4f * value_noise(p.x / 5.0f, 7.5f, 33));
    const float bottom = kBottom - 4.0f * fbm(p.x / 7.0f, 3.5f, 32) - notch;
    const float db = bottom - p.y;
    torn = db < 2.5f;
    return std::min({p.x - left, right - p.x, p.y - top, db});
  }

  // Blocky glyphs: 5x7 cells of `cell` texels, bits from the hash; `index` picks the glyph.
  static bool glyph(float u, float v, float cell, uint32_t index) {
    const int cx = int(std::floor(u / cell)), cy = int(std::floor(v / cell));
    if (cx < 0 || cx >= 5 || cy < 0 || cy >= 7) return false;
    return (hash(index, uint32_t(cy * 5 + cx), 41) & 3u) != 0u || cx == 0;
  }

  Texel albedo(Vec2 p) const {
    bool torn = false;
    const float inside = clamp01(outline(p, torn) + 0.5f);
    const float u = p.x - kLeft, v = p.y - kTop;  // sheet coordinates
    // Paper with a little grain and yellowing towards the edges.
    const float edge = std::min({u, kRight - p.x, v, kBottom - p.y});
    Rgb colour = scale(kPaper, 0.97f + 0.05f * fbm(p.x / 3.0f, p.y / 3.0f, 34, 2));
    colour = mix(colour, Rgb{0.80f, 0.72f, 0.55f}, 0.35f * smoothstep(14.0f, 0.0f, edge));

    const Rgb ink{0.11f, 0.11f, 0.13f};
    const float w = kRight - kLeft;
    if (u >= 8.0f && u < w - 8.0f && v >= 8.0f && v < 58.0f) {  // red header, white title
      colour = Rgb{0.78f, 0.16f, 0.12f};
      const float tu = u - 16.0f, tv = v - 20.0f;  // 8 glyphs of 5 * 3 texels, 3 apart
      const int g = int(std::floor(tu / 18.0f));
      if (tu >= 0.0f && g < 8 && glyph(tu - float(g) * 18.0f, tv, 3.0f, uint32_t(g)))
        colour = Rgb{0.95f, 0.93f, 0.88f};
    } else if (u >= 8.0f && u < w - 8.0f && v >= 64.0f && v < 142.0f) {  // the picture
      colour = Rgb{0.10f, 0.45f, 0.55f};
      const float sun = clamp01(24.0f + 0.5f - length(Vec2{u - 50.0f, v - 96.0f}));
      colour = mix(colour, Rgb{0.96f, 0.78f, 0.18f}, sun);
      const float hill = 118.0f - 10.0f * std::sin(u / 17.0f) - 6.0f * std::sin(u / 7.0f + 1.0f);
      if (v > hill) colour = std::fmod(u + v, 14.0f) < 5.0f ? Rgb{0.08f, 0.16f, 0.38f} : Rgb{0.16f, 0.30f, 0.62f};
    } else if (u >= 14.0f && v >= 150.0f && v < 206.0f) {  // lines of text
      const int line = int((v - 150.0f) / 9.0f);
      const float lv = v - 150.0f - float(line) * 9.0f;
      const float line_end = w - 14.0f - (line == 5 ? 70.0f : 30.0f * rand01(uint32_t(line), 0, 42));
      if (lv < 5.0f && u < line_end) {
        // Words: runs of 6..24 texels separated by 4-texel gaps, lengths from the hash.
        float start = 14.0f;
        for (uint32_t word = 0; start < line_end; ++word) {
          const float len = 6.0f + 18.0f * rand01(uint32_t(line), word + 1, 43);
          if (u >= start && u < start + len) {
            colour = ink;
            break;
          }
          start += len + 4.0f;
        }
      }
    }
    if (torn) colour = mix(colour, Rgb{0.96f, 0.95f, 0.92f}, 0.8f);  // the white paper core shows
    return {colour, inside};
  }
};

// --- crack: branching dark lines on plaster, chipped edges around them ---------------------------

struct Crack {
  std::vector<Segment> lines;

  Crack() {
    const Vec2 centre{124.0f, 132.0f};
    const float a = 0.65f;
    grow_crack(lines, centre, a, 130.0f, 1.6f, 0, 51, 14.0f, 0.55f, 0.07f);
    grow_crack(lines, centre, a + kPi, 120.0f, 1.6f, 0, 52, 14.0f, 0.55f, 0.07f);
    grow_crack(lines, centre, a + 1.9f, 70.0f, 1.1f, 1, 53, 14.0f, 0.55f, 0.07f);
  }

  Texel albedo(Vec2 p) const {
    const Nearest n = nearest_line(lines, p, 2.0f, 1.5f);
    const Rgb chipped{0.36f, 0.34f, 0.31f};
    const Rgb core{0.04f, 0.035f, 0.03f};
    return {mix(chipped, core, n.coverage), std::max(n.coverage * 0.95f, n.halo * 0.3f)};
  }
  float height(Vec2 p) const { return -2.2f * nearest_line(lines, p, 2.0f, 1.5f).groove; }
};

// --- stain: an irregular wet blotch with a darker rim and a few splashes ---------------------------

struct Stain {
  static constexpr Vec2 kCentre{128.0f, 128.0f};
  struct Drop {
    Vec2 centre;
    float radius;
  };
  std::vector<Drop> drops;

  Stain() {
    for (uint32_t i = 0; i < 6; ++i) {
      const float angle = 2.0f * kPi * rand01(i, 0, 61);
      const float dist = 72.0f + 20.0f * rand01(i, 1, 61);
      drops.push_back({kCentre + Vec2{std::cos(angle), std::sin(angle)} * dist, 4.0f + 8.0f * rand01(i, 2, 61)});
    }
  }

  Texel albedo(Vec2 p) const {
    const Vec2 d = p - kCentre;
    const float angle = std::atan2(d.y, d.x);
    const float radius = 60.0f * (0.72f + 0.5f * angular_noise(angle, 1.8f, 62));
    float dist = length(d) - radius;  // < 0 inside
    for (const Drop& drop : drops) dist = std::min(dist, length(p - drop.centre) - drop.radius);
    dist += 10.0f * (fbm(p.x / 22.0f, p.y / 22.0f, 63) - 0.5f);
    const float coverage = smoothstep(5.0f, -9.0f, dist);
    const float blotch = fbm(p.x / 26.0f, p.y / 26.0f, 64);
    const float rim = bump((dist + 4.0f) / 5.0f);  // dried-in edge, darker
    // Far from the border regardless of the noise: the decal's edges stay empty.
    const float window = smoothstep(126.0f, 110.0f, std::max(std::abs(d.x), std::abs(d.y)));
    const float alpha = coverage * window * std::min(1.0f, 0.5f + 0.3f * blotch + 0.25f * rim);
    const Rgb colour = mix(Rgb{0.12f, 0.10f, 0.075f}, Rgb{0.06f, 0.045f, 0.03f}, clamp01(blotch * 0.8f + rim * 0.5f));
    return {colour, alpha};
  }
};

}  // namespace

std::vector<DecalTexture> make_decal_textures() {
  std::vector<DecalTexture> out;
  const BulletHole bullet;
  out.push_back({"bullet_hole_albedo.png", albedo_image([&](Vec2 p) { return bullet.albedo(p); })});
  out.push_back({"bullet_hole_normal.png", normal_image([&](Vec2 p) { return bullet.height(p); })});
  const Poster poster;
  out.push_back({"poster_albedo.png", albedo_image([&](Vec2 p) { return poster.albedo(p); })});
  const Crack crack;
  out.push_back({"crack_albedo.png", albedo_image([&](Vec2 p) { return crack.albedo(p); })});
  out.push_back({"crack_normal.png", normal_image([&](Vec2 p) { return crack.height(p); })});
  const Stain stain;
  out.push_back({"stain_albedo.png", albedo_image([&](Vec2 p) { return stain.albedo(p); })});
  return out;
}

}  // namespace halogen::tools
