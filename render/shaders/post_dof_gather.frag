#version 460
// Depth of field, step 2 (post_pass.cpp): gathers over the half-size image, taps on a
// golden-angle spiral (DofData::params.w of them).
//  - The blur (out_color): out to the largest circle of confusion. A tap counts where its own
//    circle reaches this pixel; a tap behind this pixel (a larger signed CoC) also only as far
//    as this pixel's own circle reaches, so a sharp foreground is not smeared by the blurred
//    background. The post pass blends it in by the pixel's own circle.
//  - The near field (out_near, kNearField): a blurred object in front of the in-focus band
//    spreads over whatever is behind it, in focus or not, which a gather by the pixel's own
//    circle cannot show (scatter as gather, after Jimenez 2014): out to the near CoC's dilated
//    tile maximum around this pixel, the near taps (not behind this pixel) whose circles reach it. Its colour is their
//    weighted mean; its coverage is what those circles put on this pixel: each tap stands for
//    pi R^2 / taps of the search disc, and a circle of radius r spreads its pixel over pi r^2,
//    so coverage = sum(reaches * R^2 / r^2) / taps (1 inside a uniformly blurred near object, the
//    disc's share of it at its edge). Written premultiplied, for the post pass's bilinear read.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

layout(constant_id = 1) const bool kNearField = false;
layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_half;
layout(set = HALOGEN_SET_DOF_TILES, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_near_tiles;
layout(push_constant) uniform DofBlock { DofData u_dof; };
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
layout(location = 1) out vec4 out_near;

// Tap i of `taps` on the spiral out to `radius`: xy its offset, z its distance.
vec3 spiral(int i, int taps, float radius) {
  float r = radius * sqrt((float(i) + 0.5) / float(taps));
  float a = float(i) * 2.39996323;  // the golden angle
  return vec3(r * vec2(cos(a), sin(a)), r);
}

vec4 near_field(int taps, float centre_coc) {
  float search = texelFetch(u_near_tiles, ivec2(gl_FragCoord.xy) / kDofTile, 0).r * 0.5;  // half-size pixels
  if (search < 0.5) return vec4(0.0);
  vec3 sum = vec3(0.0);
  float weight = 0.0, coverage = 0.0;
  for (int i = 0; i < taps; ++i) {
    vec3 tap = spiral(i, taps, search);
    vec4 s = texture(u_half, v_uv + tap.xy * u_dof.params.yz);
    if (s.a >= 0.0 || s.a > min(centre_coc, 0.0) + 1.0) continue;  // near, and not behind this pixel
    // Its circle reaching this pixel, as much as the post pass shows that pixel blurred: a near
    // pixel barely out of focus is drawn sharp and spreads nothing.
    float r = max(-s.a * 0.5, 0.5);
    float w = clamp(r - tap.z + 0.5, 0.0, 1.0) * dof_blend(s.a);
    sum += w * s.rgb;
    weight += w;
    coverage += w * (search * search) / (r * r);
  }
  if (weight <= 0.0) return vec4(0.0);
  float a = clamp(coverage / float(taps), 0.0, 1.0);
  return vec4(sum / weight * a, a);
}

void main() {
  int taps = int(u_dof.params.w);
  vec4 centre = texture(u_half, v_uv);
  float own = abs(centre.a) * 0.5;          // this pixel's circle, half-size pixels
  float radius = u_dof.focus.w * 0.5;       // the largest circle, half-size pixels
  vec3 sum = centre.rgb;
  float weight = 1.0;
  for (int i = 0; i < taps; ++i) {
    vec3 tap = spiral(i, taps, radius);
    float r = tap.z;
    vec4 s = texture(u_half, v_uv + tap.xy * u_dof.params.yz);
    float w = clamp(abs(s.a) * 0.5 - r + 1.0, 0.0, 1.0);
    if (s.a > centre.a) w *= clamp(own - r + 1.0, 0.0, 1.0);
    sum += w * s.rgb;
    weight += w;
  }
  out_color = vec4(sum / weight, centre.a);
  out_near = kNearField ? near_field(taps, centre.a) : vec4(0.0);
}
