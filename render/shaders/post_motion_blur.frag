#version 460
// Motion blur, step 3 (post_pass.cpp; McGuire et al. 2012's reconstruction, Algorithm 3): RT0
// blurred along each tile neighbourhood's largest motion, written as RT0 stores it (the decode
// is linear, so the passes after it decode it as they decode RT0) into an RGBA16F image that
// the depth of field, the bloom and the post pass read instead of RT0: the bloom of a moving
// light is the bloom of its streak. A neighbourhood that moves less than the threshold copies
// the pixel: still regions cost a tile read and a copy.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

#include "gbuffer_set.glsl"
layout(set = HALOGEN_SET_MOTION_BLUR, binding = HALOGEN_BINDING_MOTION_BLUR_SOURCE) uniform sampler2D u_accumulation;
layout(set = HALOGEN_SET_MOTION_BLUR, binding = HALOGEN_BINDING_MOTION_BLUR_TILES) uniform sampler2D u_motion_tiles;
layout(push_constant) uniform MotionBlock { MotionBlurData u_blur; };

layout(location = 0) out vec4 out_color;

float view_depth_at(ivec2 p) {
  float d = texelFetch(u_depth, p, 0).r;
  return is_background_depth(d) ? 1e6 : -view_position_from_depth((vec2(p) + 0.5) * u_view.viewport.zw, d).z;
}
vec2 velocity_at(ivec2 p) {
  return blur_half_velocity(decode_motion(texelFetch(u_motion_spec, p, 0).rg), u_view.viewport.xy, u_blur.params.x);
}

// u_blur.params.z taps along the neighbourhood's largest motion `vn`, each weighted by whether it is
// in front and blurs over this pixel (cone), or this pixel blurs over it, or both move alike
// (cylinders).
vec3 motion_blurred(ivec2 p, vec2 vn, vec3 centre) {
  ivec2 last = ivec2(u_view.viewport.xy) - 1;
  float sx = max(length(velocity_at(p)), 0.5);
  float zx = view_depth_at(p);
  float weight = 1.0 / sx;
  vec3 sum = centre * weight;
  float j = grain_noise(uint(p.x), uint(p.y), u_blur.frame.x ^ 0x9e3779b9u);  // the taps' jitter, per frame
  int samples = int(u_blur.params.z);
  for (int i = 0; i < samples; ++i) {
    float t = mix(-1.0, 1.0, (float(i) + j + 1.0) / float(samples + 1));
    ivec2 q = clamp(ivec2(floor(vec2(p) + 0.5 + vn * t)), ivec2(0), last);
    if (q == p) continue;
    float dist = length(vec2(q - p));
    float sy = max(length(velocity_at(q)), 0.5);
    float zy = view_depth_at(q);
    float a = motion_in_front(zy, zx) * motion_cone(dist, sy) + motion_in_front(zx, zy) * motion_cone(dist, sx) +
              motion_cylinder(dist, sy) * motion_cylinder(dist, sx) * 2.0;
    weight += a;
    sum += a * texelFetch(u_accumulation, q, 0).rgb;
  }
  return sum / weight;
}

// Alpha: 1 where blurred, 0 where copied (the post pass then reads RT0 itself: the copy through
// RGBA16F may round, and a still pixel must stay bit-identical to the frame without blur).
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 centre = texelFetch(u_accumulation, p, 0).rgb;
  vec2 vn = texelFetch(u_motion_tiles, p / kMotionTile, 0).rg;
  out_color = length(vn) <= u_blur.params.y ? vec4(centre, 0.0) : vec4(motion_blurred(p, vn, centre), 1.0);
}
