#version 460
// A bloom up-sample (post_pass.cpp): the next smaller level through a 3x3 tent (weights 1 2 1,
// a source texel apart), added onto this level by the blend state, so level 0 ends as the sum
// of every level, each blurred by all the levels below it.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_source;
layout(push_constant) uniform BloomBlock { BloomData u_bloom; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

vec3 tap(float x, float y) { return texture(u_source, v_uv + vec2(x, y) * u_bloom.source.xy).rgb; }

void main() {
  vec3 c = tap(-1.0, -1.0) + 2.0 * tap(0.0, -1.0) + tap(1.0, -1.0) + 2.0 * tap(-1.0, 0.0) + 4.0 * tap(0.0, 0.0) +
           2.0 * tap(1.0, 0.0) + tap(-1.0, 1.0) + 2.0 * tap(0.0, 1.0) + tap(1.0, 1.0);
  out_color = vec4(c / 16.0, 1.0);
}
