#version 460
// MSAA's G-buffer resolve (msaa_pass.h): sample 0 of RT1-3 and of the depth into their 1x
// images, for post-processing, the particles' depth reads and the readbacks. Sample 0, not a
// mean: a mean of two surfaces' octahedral normals, depths or materials is neither surface.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_NORMAL) uniform sampler2DMS u_normal;
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_MOTION_SPEC) uniform sampler2DMS u_motion_spec;
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_ALBEDO) uniform sampler2DMS u_albedo;
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_DEPTH) uniform sampler2DMS u_depth;

layout(location = 0) out vec4 out_normal;
layout(location = 1) out vec4 out_motion_spec;
layout(location = 2) out vec4 out_albedo;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  out_normal = texelFetch(u_normal, pixel, 0);
  out_motion_spec = texelFetch(u_motion_spec, pixel, 0);
  out_albedo = texelFetch(u_albedo, pixel, 0);
  gl_FragDepth = texelFetch(u_depth, pixel, 0).r;
}
