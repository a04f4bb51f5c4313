// The talk's sun pre-pass: full-screen, marks (stencil) the pixels the sun can reach using only
// the G-buffer's sun occlusion; fully occluded pixels are discarded and never shaded. Included
// by sun_mark.frag and, per sample of a multisampled G-buffer, sun_mark_ms.frag.
#include "common.glsl"
#include "gbuffer_fetch.glsl"

layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_ALBEDO) uniform gbuffer_sampler u_albedo;  // RT3: albedo RGB, sun occlusion A

void main() {
  if (gbuffer_fetch(u_albedo, ivec2(gl_FragCoord.xy)).a < 0.5 / 255.0) discard;
}
