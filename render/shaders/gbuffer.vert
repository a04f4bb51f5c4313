#version 460
// Geometry pass vertex shader: object -> view space for the G-buffer, clip positions of this
// and the last frame for motion vectors. Per-draw data is indexed by the pushed draw index.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "draw_index.glsl"

layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_DRAWS, std430) readonly buffer DrawBlock { DrawData u_draws[]; };

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_tangent;
layout(location = 3) in vec2 in_uv;

layout(location = 0) out vec3 v_normal;   // view space
layout(location = 1) out vec4 v_tangent;  // view space, w = bitangent sign
layout(location = 2) out vec2 v_uv;
layout(location = 3) out vec4 v_clip;
layout(location = 4) out vec4 v_prev_clip;
layout(location = 5) flat out uint v_draw;  // forward lighting: the draw's light list
// (The forward multi-pass draws every surface again with depth EQUAL through this same shader:
// the same code on the same inputs gives the same position bits. `invariant gl_Position`
// would say so, but glslang decorates a struct member with it, which SPIR-V rejects.)

void main() {
  DrawData d = u_draws[u_draw_index];
  v_normal = mat3(d.normal_matrix) * in_normal;
  v_tangent = vec4(mat3(d.world_view) * in_tangent.xyz, in_tangent.w);
  v_uv = in_uv;
  v_clip = d.world_view_proj * vec4(in_position, 1.0);
  v_prev_clip = d.prev_world_view_proj * vec4(in_position, 1.0);
  v_draw = u_draw_index;
  gl_Position = v_clip;
}
