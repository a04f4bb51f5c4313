#version 460
// Depth of field, step 1 (post_pass.cpp): the half-size image the gather blurs. Per half-size
// pixel: RT0's 2x2 pixels averaged (one bilinear tap between them), and in alpha the signed
// circle of confusion (full-size pixels) of the nearest of their depths, so a near object's
// blur reaches over the edge of what is behind it.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

#include "gbuffer_set.glsl"
layout(set = HALOGEN_SET_DOF_SOURCE, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_accumulation;
layout(push_constant) uniform DofBlock { DofData u_dof; };
layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

float view_depth(ivec2 p) {
  ivec2 q = min(p, ivec2(u_view.viewport.xy) - 1);
  float d = texelFetch(u_depth, q, 0).r;
  return is_background_depth(d) ? u_dof.params.x : -view_position_from_depth((vec2(q) + 0.5) * u_view.viewport.zw, d).z;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) * 2;
  float z = min(min(view_depth(p), view_depth(p + ivec2(1, 0))), min(view_depth(p + ivec2(0, 1)), view_depth(p + ivec2(1, 1))));
  vec3 c = gbuffer_decode_accumulation(vec4(texture(u_accumulation, v_uv).rgb, 0.0));
  out_color = vec4(c, dof_coc(z, u_dof.focus.x, u_dof.focus.y, u_dof.focus.z, u_dof.focus.w));
}
