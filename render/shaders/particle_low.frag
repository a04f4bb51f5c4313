#version 460
// Particles into the low-resolution target (ParticlePass, particle_resolution 2 or 4): linear
// light, premultiplied, over a target cleared to (0, 0, 0, 1); its alpha becomes the
// transmittance (blend ZERO, ONE_MINUS_SRC_ALPHA). No depth attachment: the test against the
// world is the fade against the block's farthest depth (particle_depth.frag).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#define HALOGEN_PARTICLE_QUADS
#include "particle.glsl"

layout(set = HALOGEN_SET_PARTICLES, binding = HALOGEN_BINDING_PARTICLE_DEPTH) uniform sampler2D u_low_depth;
layout(location = 0) out vec4 out_light;

void main() {
  vec4 p = particle_fragment(texelFetch(u_low_depth, ivec2(gl_FragCoord.xy), 0).r);
  if (p.a <= 0.0 && p.r + p.g + p.b <= 0.0) discard;
  out_light = p;
}
