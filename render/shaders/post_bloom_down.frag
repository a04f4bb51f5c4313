#version 460
// A bloom down-sample (post_pass.cpp): the source at twice this target's size, five bilinear
// taps (the centre weighted 4, four diagonal ones a texel out: a 4x4 footprint; Bjorge's dual
// filter, SIGGRAPH 2015). The first level reads RT0 and keeps only what is above the threshold.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "halogen/render/shared/post_encoding.h"

layout(constant_id = 1) const bool kFirst = false;
layout(set = HALOGEN_SET_BLOOM, binding = HALOGEN_BINDING_BLOOM_SOURCE) uniform sampler2D u_source;
layout(push_constant) uniform BloomBlock { BloomData u_bloom; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

vec3 tap(vec2 offset) { return texture(u_source, v_uv + offset * u_bloom.source.xy).rgb; }

void main() {
  vec3 c = (4.0 * tap(vec2(0.0)) + tap(vec2(-1.0, -1.0)) + tap(vec2(1.0, -1.0)) + tap(vec2(-1.0, 1.0)) +
            tap(vec2(1.0, 1.0))) / 8.0;
  // RT0's decode is linear (x2 in the talk's packing), so it commutes with the filtering.
  if (kFirst) c = bloom_prefilter(gbuffer_decode_accumulation(vec4(c, 0.0)) * u_bloom.params.x, u_bloom.params.y, u_bloom.params.z);
  out_color = vec4(c, 1.0);
}
