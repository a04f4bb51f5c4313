// The body of post.frag and post_ms.frag (HALOGEN_RESOLVE_AFTER_TONE_MAP: a multisampled RT0's
// samples each through the tone curve, then averaged).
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
#ifdef HALOGEN_RESOLVE_AFTER_TONE_MAP
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_ACCUMULATION_MS) uniform sampler2DMS u_accumulation_ms;  // RT0's samples
#endif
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

// What a pixel blends its light with and adds to it before the tone curve, fetched once: the
// depth of field's blur by the pixel's circle of confusion (weight dof_t) and its near field,
// the bloom, the lens reflections. Applied to the pixel's light, or to each sample's light of a
// multisampled RT0 resolved after the tone map.
struct PixelTerms {
  float dof_t;
  vec3 dof;
  vec4 near;
  vec3 bloom;
  vec3 lens;
};

PixelTerms pixel_terms(ivec2 p) {
  PixelTerms pt;
  pt.dof_t = 0.0;
  pt.dof = pt.bloom = pt.lens = vec3(0.0);
  pt.near = vec4(0.0);
  if (kDof) {  // the half-size blur, by this pixel's own circle of confusion; in focus: untouched
    float d = texelFetch(u_depth, p, 0).r;
    float z = is_background_depth(d) ? u_post.view.x : -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
    pt.dof_t = dof_blend(dof_coc(z, u_post.dof.x, u_post.dof.y, u_post.dof.z, u_post.dof.w));
    if (pt.dof_t > 0.0) pt.dof = texture(u_dof, v_uv).rgb;
    if (kDofNear) pt.near = texture(u_dof_near, v_uv);
  }
  if (kBloom) pt.bloom = texture(u_bloom, v_uv).rgb * u_post.tone.z;  // the bloom is after exposure
  if (kLens) pt.lens = lens_reflections(v_uv);
  return pt;
}

// Display light of HDR light `hdr` at the pixel of `pt`: blended, exposed, added to, tone mapped.
vec3 display_light(vec3 hdr, PixelTerms pt) {
  if (kDof) {
    if (pt.dof_t > 0.0) hdr = mix(hdr, pt.dof, pt.dof_t);
    // The blurred near field over it, by its coverage (premultiplied: the bilinear read is exact).
    if (kDofNear) hdr = hdr * (1.0 - pt.near.a) + pt.near.rgb;
  }
  hdr *= u_post.tone.x;
  if (kBloom) hdr += pt.bloom;
  if (kLens) hdr += pt.lens;
  return tone_map(hdr, kTone, u_post.tone.y);
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  const PixelTerms pt = pixel_terms(p);
  // The motion blur's pass wrote RT0 blurred, stored as RT0 stores it (alpha 0: a still pixel, RT0's own).
  vec4 stored = kMotionBlur ? texelFetch(u_blurred, p, 0) : vec4(0.0);
#ifdef HALOGEN_RESOLVE_AFTER_TONE_MAP
  // Multisampled, each of RT0's samples through the tone curve, then their mean
  // (RendererSettings::msaa_resolve_after_tone_map): a bright edge keeps its coverage instead of
  // saturating the pixel. A motion-blurred pixel is the blur's (of the linear resolve), once.
  vec3 display = vec3(0.0);
  if (stored.a >= 0.5) {
    display = display_light(gbuffer_decode_accumulation(stored), pt);
  } else {
    const int samples = textureSamples(u_accumulation_ms);
    for (int s = 0; s < samples; ++s)
      display += display_light(gbuffer_decode_accumulation(texelFetch(u_accumulation_ms, p, s)), pt);
    display /= float(samples);
  }
#else
  if (stored.a < 0.5) stored = texelFetch(u_accumulation, p, 0);
  vec3 display = display_light(gbuffer_decode_accumulation(stored), pt);
#endif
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
