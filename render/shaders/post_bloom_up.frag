#version 460
// A bloom up-sample (post_pass.cpp): the next smaller level through a 3x3 tent (weights 1 2 1,
// a source texel apart, in four bilinear taps), added onto this level by the blend state, so level 0 ends as the sum
// of every level, each blurred by all the levels below it.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_source;
layout(push_constant) uniform BloomBlock { BloomData u_bloom; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

// Four bilinear taps half a texel out on the diagonals: each averages 2x2 texels, and their sum
// weighs the 3x3 around the centre exactly 1 2 1 (/16 in each direction), for 4 fetches, not 9.
vec3 tap(float x, float y) { return texture(u_source, v_uv + vec2(x, y) * u_bloom.source.xy).rgb; }

void main() {
  vec3 c = tap(-0.5, -0.5) + tap(0.5, -0.5) + tap(-0.5, 0.5) + tap(0.5, 0.5);
  out_color = vec4(c * 0.25, 1.0);
}
