#version 460
// Output: the light accumulation decoded from [0..2] into the display image. Colour
// correction, motion blur and the rest of post-processing replace this with their own pass.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 1, binding = 0) uniform sampler2D u_accumulation;  // RT0

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  vec3 c = decode_accumulation(texelFetch(u_accumulation, ivec2(gl_FragCoord.xy), 0));
  out_color = vec4(min(c, vec3(1.0)), 1.0);
}
