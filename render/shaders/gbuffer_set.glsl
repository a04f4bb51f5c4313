// The G-buffer as the light passes, the output and the tiled shaders sample it: set 1, bindings
// 0..3 of the lighting set (and of the tiled set, which keeps the same numbers: bindings.h).
// With HALOGEN_MSAA defined (the _ms shader variants) the targets are multisampled and
// gbuffer_fetch reads the sample this invocation shades: reading gl_SampleID makes the whole
// shader run per sample, gl_FragCoord at the sample's position.
#ifndef HALOGEN_GBUFFER_SET_GLSL
#define HALOGEN_GBUFFER_SET_GLSL
#include "gbuffer_fetch.glsl"
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_NORMAL) uniform gbuffer_sampler u_normal;            // RT1
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_MOTION_SPEC) uniform gbuffer_sampler u_motion_spec;  // RT2
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_ALBEDO) uniform gbuffer_sampler u_albedo;            // RT3
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_DEPTH) uniform gbuffer_sampler u_depth;
#if defined(HALOGEN_MSAA_PIXEL) || defined(HALOGEN_MSAA_LOOP)
// The mean of the pixel's samples' depths (gbuffer_fetch.glsl: the depth at the centre).
float gbuffer_mean_depth(ivec2 pixel) {
  const int samples = textureSamples(u_depth);
  float sum = 0.0;
  for (int s = 0; s < samples; ++s) sum += texelFetch(u_depth, pixel, s).r;
  return sum / float(samples);
}
#endif
#endif
