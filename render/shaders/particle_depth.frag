#version 460
// The low-resolution particles' depth (ParticlePass): per k x k block of the frame's depth
// (k = particle_resolution) the farthest view depth, so a particle in front of any of the
// block's surfaces is drawn into its texel and the upsample decides per pixel.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer_set.glsl"
#include "particle.glsl"

layout(location = 0) out float out_depth;

void main() {
  int k = int(u_particles.params.y);
  ivec2 base = ivec2(gl_FragCoord.xy) * k;
  ivec2 last = textureSize(u_depth, 0) - 1;
  float farthest = 0.0;
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x) farthest = max(farthest, scene_view_depth(u_depth, min(base + ivec2(x, y), last)));
  out_depth = farthest;
}
