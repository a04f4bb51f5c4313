#version 460
// MSAA's edge pass (msaa_pass.h): sets the stencil's edge bit on the pixels whose samples
// differ, which the light passes then shade per sample; every other pixel is shaded once. Runs
// once per pixel and reads all its samples: one differs from sample 0 when one is background and
// the other not, one is the weapon and the other the world, their view depths differ by more
// than the depth threshold's share, their normals by more than the normal threshold's angle, or
// their albedo and sun occlusion, or specular power and intensity, by more than the material
// threshold. Other pixels are discarded, so only edges are written (and counted by the query).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#define HALOGEN_MSAA_PIXEL 1
#include "gbuffer_set.glsl"

// x: relative view depth, y: the normals' least cosine, z: the material's largest difference.
layout(push_constant) uniform EdgeBlock { vec4 u_thresholds; };

bool differs(ivec2 pixel, int s, float depth0, float z0, vec3 normal0, vec4 albedo0, vec2 spec0, vec2 uv) {
  float depth = texelFetch(u_depth, pixel, s).r;
  if (is_background_depth(depth) != is_background_depth(depth0) ||
      gbuffer_is_weapon_depth(depth) != gbuffer_is_weapon_depth(depth0))
    return true;
  if (is_background_depth(depth0)) return false;
  float z = view_position_from_depth(uv, depth).z;
  vec3 normal = gbuffer_decode_normal(texelFetch(u_normal, pixel, s).xy);
  vec4 albedo = texelFetch(u_albedo, pixel, s);
  vec2 spec = texelFetch(u_motion_spec, pixel, s).zw;
  return abs(z - z0) > u_thresholds.x * abs(z0) || dot(normal, normal0) < u_thresholds.y ||
         any(greaterThan(abs(albedo - albedo0), vec4(u_thresholds.z))) ||
         any(greaterThan(abs(spec - spec0), vec2(u_thresholds.z)));
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec2 uv = gl_FragCoord.xy * u_view.viewport.zw;
  float depth0 = texelFetch(u_depth, pixel, 0).r;
  float z0 = view_position_from_depth(uv, depth0).z;
  vec3 normal0 = gbuffer_decode_normal(texelFetch(u_normal, pixel, 0).xy);
  vec4 albedo0 = texelFetch(u_albedo, pixel, 0);
  vec2 spec0 = texelFetch(u_motion_spec, pixel, 0).zw;
  int samples = textureSamples(u_depth);
  bool edge = false;
  for (int s = 1; s < samples && !edge; ++s) edge = differs(pixel, s, depth0, z0, normal0, albedo0, spec0, uv);
  if (!edge) discard;
}
