#version 460
// The talk's sun pre-pass: full-screen, marks (stencil) the pixels the sun can reach using only
// the G-buffer's sun occlusion; fully occluded pixels are discarded and never shaded.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_ALBEDO) uniform sampler2D u_albedo;  // RT3: albedo RGB, sun occlusion A

void main() {
  if (texelFetch(u_albedo, ivec2(gl_FragCoord.xy), 0).a < 0.5 / 255.0) discard;
}
