#version 460
// Particles at full size (ParticlePass, RendererSettings::particle_resolution 1): over RT0 with
// premultiplied alpha, depth tested by the hardware against the world (the weapon is in front of
// every particle) and faded against the same depth, sampled (soft edges).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer_set.glsl"
#define HALOGEN_PARTICLE_QUADS
#include "particle.glsl"

layout(location = 0) out vec4 out_light;

void main() {
  vec4 p = particle_fragment(scene_view_depth(u_depth, ivec2(gl_FragCoord.xy)));
  if (p.a <= 0.0 && p.r + p.g + p.b <= 0.0) discard;
  // Blended as  rgb' = src + rgb * (1 - a)  (RT0's alpha, the decals' intensity, is kept).
  out_light = vec4(gbuffer_encode_accumulation(p.rgb, vec3(0.0)).rgb, p.a);
}
