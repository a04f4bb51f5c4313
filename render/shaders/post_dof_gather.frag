#version 460
// Depth of field, step 2 (post_pass.cpp): a gather over the half-size image, kDofTaps taps on a
// golden-angle spiral out to the largest circle of confusion. A tap counts where its own circle
// reaches this pixel; a tap behind this pixel (a larger signed CoC) also only as far as this
// pixel's own circle reaches, so a sharp foreground is not smeared by the blurred background.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_half;
layout(push_constant) uniform DofBlock { DofData u_dof; };
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  vec4 centre = texture(u_half, v_uv);
  float own = abs(centre.a) * 0.5;          // this pixel's circle, half-size pixels
  float radius = u_dof.focus.w * 0.5;       // the largest circle, half-size pixels
  vec3 sum = centre.rgb;
  float weight = 1.0;
  for (int i = 0; i < kDofTaps; ++i) {
    float r = radius * sqrt((float(i) + 0.5) / float(kDofTaps));
    float a = float(i) * 2.39996323;  // the golden angle
    vec2 offset = r * vec2(cos(a), sin(a));
    vec4 s = texture(u_half, v_uv + offset * u_dof.params.yz);
    float w = clamp(abs(s.a) * 0.5 - r + 1.0, 0.0, 1.0);
    if (s.a > centre.a) w *= clamp(own - r + 1.0, 0.0, 1.0);
    sum += w * s.rgb;
    weight += w;
  }
  out_color = vec4(sum / weight, centre.a);
}
