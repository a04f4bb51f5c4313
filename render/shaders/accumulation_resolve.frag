#version 460
// MSAA's light accumulation resolve (msaa_pass.h): RT0's samples averaged into its 1x image.
// The encoding is linear in the light (gbuffer_encoding.h) and an sRGB texel reads back
// linear, so this is the mean of the samples' light, encoded once by the sRGB target.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 1, binding = HALOGEN_BINDING_ACCUMULATION) uniform sampler2DMS u_accumulation;

layout(location = 0) out vec4 out_accumulation;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  int samples = textureSamples(u_accumulation);
  vec4 sum = vec4(0.0);
  for (int s = 0; s < samples; ++s) sum += texelFetch(u_accumulation, pixel, s);
  out_accumulation = sum / float(samples);
}
