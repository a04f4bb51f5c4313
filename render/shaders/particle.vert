#version 460
// The particle passes' vertices (ParticlePass): the corners extraction generated and lit
// (render::ParticleVertex), in the frame's space.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) in vec3 in_position;
// Packed as render::ParticleVertex stores them (read as integers and unpacked here, which every
// device's vertex fetch does the same way).
layout(location = 1) in uint in_uv;     // unorm16 x 2
layout(location = 2) in uvec2 in_color;  // half x 4: premultiplied light, coverage
layout(location = 0) out vec2 v_uv;
layout(location = 1) out vec4 v_color;
layout(location = 2) out float v_depth;  // view depth, positive in front of the camera

void main() {
  vec4 view = u_view.view * vec4(in_position, 1.0);
  v_uv = unpackUnorm2x16(in_uv);
  v_color = vec4(unpackHalf2x16(in_color.x), unpackHalf2x16(in_color.y));
  v_depth = -view.z;
  gl_Position = u_view.proj * view;
}
