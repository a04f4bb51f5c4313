#version 460
// The low-resolution particles over RT0 at full size (ParticlePass): a depth-aware upsample.
// Where the four low-resolution texels around a pixel agree with its depth (within the relative
// tolerance params.z) they are blended bilinearly; at a depth edge the one nearest in depth is
// taken, so a particle behind a pillar does not bleed over it. Blended as
// rgb' = light + rgb * transmittance (ONE, SRC_ALPHA); the weapon's pixels are left alone.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "gbuffer_set.glsl"
#include "particle.glsl"

layout(set = HALOGEN_SET_PARTICLES, binding = HALOGEN_BINDING_PARTICLE_DEPTH) uniform sampler2D u_low_depth;
layout(set = HALOGEN_SET_PARTICLES, binding = HALOGEN_BINDING_PARTICLE_LIGHT) uniform sampler2D u_low_light;
layout(location = 0) out vec4 out_light;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float stored = texelFetch(u_depth, pixel, 0).r;
  if (!is_background_depth(stored) && gbuffer_is_weapon_depth(stored)) discard;
  float depth = scene_view_depth(u_depth, pixel);
  float k = u_particles.params.y;
  vec2 low = (vec2(pixel) + 0.5) / k - 0.5;
  ivec2 origin = ivec2(floor(low));
  vec2 f = low - vec2(origin);
  ivec2 last = textureSize(u_low_light, 0) - 1;
  const ivec2 kOffsets[4] = ivec2[4](ivec2(0, 0), ivec2(1, 0), ivec2(0, 1), ivec2(1, 1));
  float weights[4] = float[4]((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
  vec4 bilinear = vec4(0.0), nearest = vec4(0.0, 0.0, 0.0, 1.0);
  float nearest_gap = 3.0e38;
  bool agree = true;
  for (int i = 0; i < 4; ++i) {
    ivec2 q = clamp(origin + kOffsets[i], ivec2(0), last);
    vec4 light = texelFetch(u_low_light, q, 0);
    float gap = abs(texelFetch(u_low_depth, q, 0).r - depth);
    agree = agree && gap <= u_particles.params.z * depth;
    bilinear += weights[i] * light;
    if (gap < nearest_gap) {
      nearest_gap = gap;
      nearest = light;
    }
  }
  vec4 p = agree ? bilinear : nearest;
  if (p.a >= 1.0 && p.r + p.g + p.b <= 0.0) discard;  // no particle here
  out_light = vec4(gbuffer_encode_accumulation(p.rgb, vec3(0.0)).rgb, p.a);
}
