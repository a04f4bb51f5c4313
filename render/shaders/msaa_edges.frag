#version 460
// MSAA's edge pass (msaa_pass.h): sets the stencil's edge bit on the pixels whose samples
// differ (msaa_edge.glsl), which the light passes then shade per sample; every other pixel is
// shaded once. Runs once per pixel and reads all its samples; other pixels are discarded, so
// only edges are written (and counted by the query).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#define HALOGEN_MSAA_PIXEL 1
#include "gbuffer_set.glsl"
#include "msaa_edge.glsl"

// x: relative view depth, y: the normals' least cosine, z: the material's largest difference.
layout(push_constant) uniform EdgeBlock { vec4 u_thresholds; };

void main() {
  if (!msaa_edge(ivec2(gl_FragCoord.xy), gl_FragCoord.xy * u_view.viewport.zw, u_thresholds.xyz)) discard;
}
