#version 460
// The post pass (docs/RENDERING.md "Post-processing"): RT0's HDR light (or the motion blur
// pass's image of it), blended with the depth of field's blur by the pixel's circle of
// confusion and covered by its blurred near field, times the exposure, plus the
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
layout(constant_id = 7) const bool kLens = false;
layout(constant_id = 8) const bool kDofNear = false;

layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_ACCUMULATION) uniform sampler2D u_accumulation;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_BLOOM) uniform sampler2D u_bloom;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_NEAR) uniform sampler3D u_lut_near;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_FAR) uniform sampler3D u_lut_far;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_BLURRED) uniform sampler2D u_blurred;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_DOF) uniform sampler2D u_dof;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_DOF_NEAR) uniform sampler2D u_dof_near;
layout(push_constant) uniform PostBlock { PostData u_post; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

// Internal lens reflections (after J. Chapman's pseudo lens flare): the bright, blurred first
// bloom level seen mirrored through the screen's centre, `ghosts` times at steps along the line
// to the centre, each fading towards the screen's edge and tinted from warm to cool, plus a halo
// through a ring around the centre. The bright image only: lights, not surfaces, reflect.
vec3 lens_reflections(vec2 uv) {
  vec2 flipped = vec2(1.0) - uv;
  vec2 to_centre = (vec2(0.5) - flipped) * u_post.lens.z;
  int ghosts = int(u_post.lens.y);
  vec3 sum = vec3(0.0);
  for (int i = 0; i < ghosts; ++i) {
    vec2 at = fract(flipped + to_centre * float(i));
    float w = pow(max(1.0 - length(vec2(0.5) - at) / 0.70710678, 0.0), 10.0);
    vec3 tint = mix(vec3(1.0, 0.75, 0.45), vec3(0.45, 0.7, 1.0), ghosts > 1 ? float(i) / float(ghosts - 1) : 0.0);
    sum += texture(u_bloom, at).rgb * w * tint;
  }
  sum *= u_post.lens.x;
  vec2 to_centre_screen = (vec2(0.5) - flipped) * vec2(u_post.lens.w, 1.0);  // in screen heights
  float len = length(to_centre_screen);
  if (len > 1e-6) {
    vec2 halo_at = flipped + to_centre_screen / len * u_post.view.z * vec2(1.0 / u_post.lens.w, 1.0);
    float w = pow(max(1.0 - length(vec2(0.5) - halo_at) / 0.70710678, 0.0), 5.0);
    sum += texture(u_bloom, clamp(halo_at, vec2(0.0), vec2(1.0))).rgb * w * u_post.view.y;
  }
  return sum;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  // The motion blur's pass wrote RT0 blurred, stored as RT0 stores it (alpha 0: a still pixel, RT0's own).
  vec4 stored = kMotionBlur ? texelFetch(u_blurred, p, 0) : vec4(0.0);
  if (stored.a < 0.5) stored = texelFetch(u_accumulation, p, 0);
  vec3 hdr = gbuffer_decode_accumulation(stored);
  if (kDof) {  // the half-size blur, by this pixel's own circle of confusion; in focus: untouched
    float d = texelFetch(u_depth, p, 0).r;
    float z = is_background_depth(d) ? u_post.view.x : -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
    float t = dof_blend(dof_coc(z, u_post.dof.x, u_post.dof.y, u_post.dof.z, u_post.dof.w));
    if (t > 0.0) hdr = mix(hdr, texture(u_dof, v_uv).rgb, t);
    // The blurred near field over it, by its coverage (premultiplied: the bilinear read is exact).
    if (kDofNear) {
      vec4 near = texture(u_dof_near, v_uv);
      hdr = hdr * (1.0 - near.a) + near.rgb;
    }
  }
  hdr *= u_post.tone.x;
  if (kBloom) hdr += texture(u_bloom, v_uv).rgb * u_post.tone.z;  // the bloom is after exposure
  if (kLens) hdr += lens_reflections(v_uv);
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
