#version 460
// The post pass (docs/RENDERING.md "Post-processing"): RT0's HDR light, motion-blurred where the
// tile neighbourhood moves (McGuire et al. 2012's reconstruction), blended with the depth of
// field's blur by the pixel's circle of confusion, times the exposure, plus the
// bloom, through the tone curve into display light; with colour correction or grain, encoded to
// sRGB, corrected by the near and far LUTs blended by depth, grain added, decoded again; written
// to the display image (whose sRGB format encodes: the shader writes linear). Each effect is a specialization constant, so
// a pipeline runs only what the frame has on (lavapipe runs both sides of a uniform branch).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

#include "gbuffer_set.glsl"
layout(constant_id = 1) const uint kTone = 0u;  // kToneClamp, kToneReinhard, kToneAces
layout(constant_id = 2) const bool kBloom = false;
layout(constant_id = 3) const bool kGrade = false;
layout(constant_id = 4) const bool kGrain = false;
layout(constant_id = 5) const bool kMotionBlur = false;
layout(constant_id = 6) const bool kDof = false;

layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_ACCUMULATION) uniform sampler2D u_accumulation;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_BLOOM) uniform sampler2D u_bloom;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_NEAR) uniform sampler3D u_lut_near;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_FAR) uniform sampler3D u_lut_far;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_MOTION_TILES) uniform sampler2D u_motion_tiles;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_DOF) uniform sampler2D u_dof;
layout(push_constant) uniform PostBlock { PostData u_post; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

vec3 hdr_at(ivec2 p) { return gbuffer_decode_accumulation(texelFetch(u_accumulation, p, 0)); }
float view_depth_at(ivec2 p) {
  float d = texelFetch(u_depth, p, 0).r;
  return is_background_depth(d) ? 1e6 : -view_position_from_depth((vec2(p) + 0.5) * u_view.viewport.zw, d).z;
}
vec2 velocity_at(ivec2 p) {
  return blur_half_velocity(decode_motion(texelFetch(u_motion_spec, p, 0).rg), u_view.viewport.xy, u_post.motion.x);
}

// McGuire et al. 2012, Algorithm 3: kMotionSamples taps along the neighbourhood's largest
// motion, each weighted by whether it is in front and blurs over this pixel (cone), or this
// pixel blurs over it, or both move alike (cylinders). A neighbourhood that moves less than
// the threshold returns the pixel itself, untouched: still regions cost a tile read.
vec3 motion_blurred(ivec2 p, vec3 centre) {
  vec2 vn = texelFetch(u_motion_tiles, p / kMotionTile, 0).rg;
  if (length(vn) <= u_post.motion.y) return centre;
  ivec2 last = ivec2(u_view.viewport.xy) - 1;
  float sx = max(length(velocity_at(p)), 0.5);
  float zx = view_depth_at(p);
  float weight = 1.0 / sx;
  vec3 sum = centre * weight;
  float j = grain_noise(uint(p.x), uint(p.y), u_post.frame.x ^ 0x9e3779b9u);  // the taps' jitter, per frame
  for (int i = 0; i < kMotionSamples; ++i) {
    float t = mix(-1.0, 1.0, (float(i) + j + 1.0) / float(kMotionSamples + 1));
    ivec2 q = clamp(ivec2(floor(vec2(p) + 0.5 + vn * t)), ivec2(0), last);
    if (q == p) continue;
    float dist = length(vec2(q - p));
    float sy = max(length(velocity_at(q)), 0.5);
    float zy = view_depth_at(q);
    float a = motion_in_front(zy, zx) * motion_cone(dist, sy) + motion_in_front(zx, zy) * motion_cone(dist, sx) +
              motion_cylinder(dist, sy) * motion_cylinder(dist, sx) * 2.0;
    weight += a;
    sum += a * hdr_at(q);
  }
  return sum / weight;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 hdr = hdr_at(p);
  if (kMotionBlur) hdr = motion_blurred(p, hdr);
  if (kDof) {  // the half-size blur, by this pixel's own circle of confusion; in focus: untouched
    float d = texelFetch(u_depth, p, 0).r;
    float z = is_background_depth(d) ? u_post.view.x : -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
    float t = dof_blend(dof_coc(z, u_post.dof.x, u_post.dof.y, u_post.dof.z, u_post.dof.w));
    if (t > 0.0) hdr = mix(hdr, texture(u_dof, v_uv).rgb, t);
  }
  hdr *= u_post.tone.x;
  if (kBloom) hdr += texture(u_bloom, v_uv).rgb * u_post.tone.z;  // the bloom is after exposure
  vec3 display = tone_map(hdr, kTone, u_post.tone.y);
  if (!kGrade && !kGrain) {
    out_color = vec4(display, 1.0);
    return;
  }
  vec3 e = srgb_encode3(display);
  if (kGrade) {
    // Texel i of an n-texel LUT holds the input i / (n - 1): its centre is at (i + 0.5) / n.
    float n = u_post.color.z;
    vec3 uvw = e * ((n - 1.0) / n) + 0.5 / n;
    float d = texelFetch(u_depth, p, 0).r;
    float z = is_background_depth(d) ? 1e30 : -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
    float t = clamp((z - u_post.color.x) / (u_post.color.y - u_post.color.x), 0.0, 1.0);
    // One LUT outside the blend band (most pixels): a 3D fetch is dear on lavapipe.
    if (t <= 0.0) e = texture(u_lut_near, uvw).rgb;
    else if (t >= 1.0) e = texture(u_lut_far, uvw).rgb;
    else e = mix(texture(u_lut_near, uvw).rgb, texture(u_lut_far, uvw).rgb, t);
  }
  if (kGrain) e += grain_noise(uint(p.x), uint(p.y), u_post.frame.x) * u_post.tone.w;
  out_color = vec4(srgb_decode3(e), 1.0);
}
