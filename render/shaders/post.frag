#version 460
// The post pass (docs/RENDERING.md "Post-processing"): RT0's HDR light times the exposure, plus
// the bloom, through the tone curve into display light, encoded to sRGB, colour-corrected by the
// near and far LUTs blended by depth, grain added, and written to the display image (whose sRGB
// format encodes again: the shader writes linear). Each effect is a specialization constant, so
// a pipeline runs only what the frame has on (lavapipe runs both sides of a uniform branch).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

#include "gbuffer_set.glsl"
layout(constant_id = 1) const uint kTone = 0u;  // kToneClamp, kToneReinhard, kToneAces
layout(constant_id = 2) const bool kBloom = false;
layout(constant_id = 3) const bool kGrade = false;
layout(constant_id = 4) const bool kGrain = false;

layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_ACCUMULATION) uniform sampler2D u_accumulation;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_BLOOM) uniform sampler2D u_bloom;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_NEAR) uniform sampler3D u_lut_near;
layout(set = HALOGEN_SET_POST, binding = HALOGEN_BINDING_POST_LUT_FAR) uniform sampler3D u_lut_far;
layout(push_constant) uniform PostBlock { PostData u_post; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 hdr = gbuffer_decode_accumulation(texelFetch(u_accumulation, p, 0)) * u_post.tone.x;
  if (kBloom) hdr += texture(u_bloom, v_uv).rgb * u_post.tone.z;  // the bloom is after exposure
  vec3 e = srgb_encode3(tone_map(hdr, kTone, u_post.tone.y));
  if (kGrade) {
    // Texel i of an n-texel LUT holds the input i / (n - 1): its centre is at (i + 0.5) / n.
    float n = u_post.color.z;
    vec3 uvw = e * ((n - 1.0) / n) + 0.5 / n;
    float d = texelFetch(u_depth, p, 0).r;
    float z = is_background_depth(d) ? 1e30 : -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
    float t = clamp((z - u_post.color.x) / (u_post.color.y - u_post.color.x), 0.0, 1.0);
    e = mix(texture(u_lut_near, uvw).rgb, texture(u_lut_far, uvw).rgb, t);
  }
  if (kGrain) e += grain_noise(uint(p.x), uint(p.y), u_post.frame.x) * u_post.tone.w;
  out_color = vec4(srgb_decode3(e), 1.0);
}
