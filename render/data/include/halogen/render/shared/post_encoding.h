// The one definition of the post-processing arithmetic (docs/RENDERING.md "Post-processing"),
// compiled as GLSL (render/shaders/post*.frag include it) and as C++ (namespace
// halogen::encoding: the LUT baker in render/data/src/post.cpp and the tests), so a test checks
// the curves the shader runs. Same subset as gbuffer_encoding.h: no references, no overloading.
#ifndef HALOGEN_POST_ENCODING_H
#define HALOGEN_POST_ENCODING_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halogen::encoding {
using namespace glm;
#define HG_FN inline
#define HG_CONST constexpr
#else
#define HG_FN
#define HG_CONST const
#endif

// ToneCurve (post.h) as the shader's specialization constant.
HG_CONST uint kToneClamp = 0u;
HG_CONST uint kToneReinhard = 1u;
HG_CONST uint kToneAces = 2u;

// Linear HDR light (after exposure) -> linear display light in [0, 1], per channel.
//   clamp:    min(x, 1)
//   reinhard: x (1 + x / W^2) / (1 + x): slope 1 at black, W maps to exactly 1 (W = 2: the
//             talk's whole [0..2] accumulation is shown, nothing clips below it); above W clamps
//   aces:     x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14) (Narkowicz 2015), clamped: a toe
//             and a shoulder, 1 reached at x = 7.24 (for the reference mode's float range)
HG_FN float tone_channel(float x, uint curve, float white) {
  x = max(x, 0.0f);
  if (curve == kToneReinhard) return min(x * (1.0f + x / (white * white)) / (1.0f + x), 1.0f);
  if (curve == kToneAces) return clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
  return min(x, 1.0f);
}
HG_FN vec3 tone_map(vec3 hdr, uint curve, float white) {
  return vec3(tone_channel(hdr.x, curve, white), tone_channel(hdr.y, curve, white), tone_channel(hdr.z, curve, white));
}

// The sRGB transfer functions (IEC 61966-2-1), per channel: the display image's encoding, and
// the space the colour correction's curves and LUT work in.
HG_FN float srgb_encode(float linear) {
  linear = clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * pow(linear, 1.0f / 2.4f) - 0.055f;
}
HG_FN float srgb_decode(float encoded) {
  encoded = clamp(encoded, 0.0f, 1.0f);
  return encoded <= 0.04045f ? encoded / 12.92f : pow((encoded + 0.055f) / 1.055f, 2.4f);
}
HG_FN vec3 srgb_encode3(vec3 c) { return vec3(srgb_encode(c.x), srgb_encode(c.y), srgb_encode(c.z)); }
HG_FN vec3 srgb_decode3(vec3 c) { return vec3(srgb_decode(c.x), srgb_decode(c.y), srgb_decode(c.z)); }

// Bloom's soft threshold (the quadratic knee): the part of `c` that blooms, scaled by how far
// its brightest channel is above `threshold`, a smooth ramp over [threshold - knee, threshold + knee].
HG_FN vec3 bloom_prefilter(vec3 c, float threshold, float knee) {
  float bright = max(max(c.x, c.y), c.z);
  float k = max(knee, 1e-5f);
  float soft = clamp(bright - threshold + k, 0.0f, 2.0f * k);
  soft = soft * soft / (4.0f * k);
  float w = max(soft, bright - threshold) / max(bright, 1e-5f);
  return c * w;
}

// One colour-correction channel (ColorGrade in post.h): lift, gain, gamma, contrast, brightness
// on a display-encoded value in [0, 1].
HG_FN float grade_channel(float v, float lift, float gamma, float gain, float contrast, float brightness) {
  float lifted = max(gain * (v + lift * (1.0f - v)), 0.0f);
  float curved = pow(lifted, 1.0f / gamma);
  return clamp((curved - 0.5f) * contrast + 0.5f + brightness, 0.0f, 1.0f);
}

// Film grain: a uniform value in [-0.5, 0.5) from the pixel and the frame index (an integer
// hash: the same bits on every run; 'lowbias32', C. Wellons' hash-prospector).
HG_FN uint grain_hash(uint x) {
  x ^= x >> 16u;
  x *= 0x7feb352du;
  x ^= x >> 15u;
  x *= 0x846ca68bu;
  x ^= x >> 16u;
  return x;
}
HG_FN float grain_noise(uint px, uint py, uint frame) {
  uint h = grain_hash(px + grain_hash(py + grain_hash(frame)));
  return float(h >> 8u) * (1.0f / 16777216.0f) - 0.5f;
}

// Motion blur (McGuire et al. 2012, "A Reconstruction Filter for Plausible Motion Blur"): the
// screen is cut into kMotionTile-pixel tiles; a pixel's blur is its motion over the shutter,
// halved (the paper's half-velocity: the blur reaches this far on each side), at most one tile.
HG_CONST int kMotionTile = 16;
HG_CONST float kMotionSoftDepth = 0.25f;   // metres: the soft depth compare's extent
HG_FN vec2 blur_half_velocity(vec2 motion_uv, vec2 viewport, float shutter) {
  vec2 v = motion_uv * viewport * (0.5f * shutter);
  float len = length(v);
  return len > float(kMotionTile) ? v * (float(kMotionTile) / len) : v;
}
// 1 where the sample at depth `sample_depth` lies in front of (or at) `pixel_depth`, falling
// to 0 over kMotionSoftDepth behind it (depths positive, metres from the eye).
HG_FN float motion_in_front(float sample_depth, float pixel_depth) {
  return clamp(1.0f - (sample_depth - pixel_depth) / kMotionSoftDepth, 0.0f, 1.0f);
}
HG_FN float motion_cone(float distance, float speed) { return clamp(1.0f - distance / speed, 0.0f, 1.0f); }
HG_FN float motion_cylinder(float distance, float speed) {
  return 1.0f - smoothstep(0.95f * speed, 1.05f * speed, distance);
}

// Depth of field (DepthOfField in post.h): the circle of confusion's radius in full-size
// pixels at view depth `depth`, negative in front of the in-focus band, positive behind it,
// 0 inside it; it reaches max_radius `transition` metres past the band's edge.
HG_FN float dof_coc(float depth, float focus_distance, float focus_range, float transition, float max_radius) {
  float near_edge = focus_distance - 0.5f * focus_range;
  float far_edge = focus_distance + 0.5f * focus_range;
  if (depth < near_edge) return -clamp((near_edge - depth) / transition, 0.0f, 1.0f) * max_radius;
  if (depth > far_edge) return clamp((depth - far_edge) / transition, 0.0f, 1.0f) * max_radius;
  return 0.0f;
}
// How much of the blurred image a pixel of CoC radius `coc` shows: none below half a pixel,
// all from 1.5 pixels.
HG_FN float dof_blend(float coc) { return clamp(abs(coc) - 0.5f, 0.0f, 1.0f); }
// The near field's tiles (kDofTile half-size pixels, kMotionTile full-size ones, a side): per
// tile the largest near CoC, then per tile the largest of those within reach of it (a tile
// dx, dy tiles away is kMotionTile * (max(|dx|, |dy|) - 1) pixels away at least), out to
// kDofTileReach tiles (32 pixels, DepthOfField::max_radius_px's top).
HG_CONST int kDofTile = 8;
HG_CONST int kDofTileReach = 2;

#ifdef __cplusplus
}  // namespace halogen::encoding
#endif
#undef HG_FN
#undef HG_CONST

#endif
