#version 460
// Sun (directional light): full-screen, Phong, added into the light accumulation (RT0).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 1, binding = 0) uniform sampler2D u_normal;      // RT1
layout(set = 1, binding = 1) uniform sampler2D u_motion_spec; // RT2
layout(set = 1, binding = 2) uniform sampler2D u_albedo;      // RT3
layout(set = 1, binding = 3) uniform sampler2D u_depth;

layout(push_constant) uniform SunBlock { SunLightData u_sun; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_light;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(u_depth, pixel, 0).r;
  vec3 position = view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, depth);
  vec3 n = decode_normal(texelFetch(u_normal, pixel, 0).xy);
  vec4 ms = texelFetch(u_motion_spec, pixel, 0);
  vec4 albedo_occlusion = texelFetch(u_albedo, pixel, 0);
  vec3 v = normalize(-position);
  vec3 l = u_sun.direction.xyz;
  vec3 light = u_sun.color.rgb * phong(albedo_occlusion.rgb, ms.w, decode_spec_power(ms.z), n, l, v);
  light *= albedo_occlusion.a;  // sun occlusion (pre-baked; real-time shadows arrive with CSM)
  out_light = encode_accumulation(light);
}
