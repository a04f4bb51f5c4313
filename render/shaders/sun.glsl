// The sun (directional light), included by sun.frag and sun_cascades.frag: full-screen,
// Phong, added into the light accumulation (RT0), scaled by min(real-time shadow from the
// cascades, the G-buffer's sun occlusion). Two pipelines rather than a branch: lavapipe runs
// both sides of a uniform branch, and the cascade lookup would cost every unshadowed sun.
#include "common.glsl"

#include "gbuffer_set.glsl"
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_CASCADE_MAP) uniform sampler2DShadow u_cascades;  // 2x2 tiles of 512x512
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_SUN_SHADOW, std140) uniform SunShadowBlock { SunShadowData u_sun_shadow; };

layout(push_constant) uniform SunBlock { SunLightData u_sun; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_light;

#if SUN_CASCADES
// 1 lit .. 0 shadowed. The cascade is the first whose split lies beyond the pixel's view depth;
// 3x3 PCF taps (each a hardware 2x2 compare) stay inside the cascade's tile.
float sun_shadow(vec3 position, vec3 n) {
  float view_depth = -position.z;
  int count = int(u_sun_shadow.params.x);
  int c = 0;
  while (c < count && view_depth > u_sun_shadow.split_far[c]) ++c;
  if (c >= count) return 1.0;
  vec3 p = position + n * u_sun_shadow.normal_offset[c];
  vec3 ndc = (u_sun_shadow.view_to_cascade_clip[c] * vec4(p, 1.0)).xyz;
  float texel = u_sun_shadow.params.w;  // one texel of a cascade tile
  vec2 uv = clamp(ndc.xy * 0.5 + 0.5, vec2(2.0 * texel), vec2(1.0 - 2.0 * texel));
  uv = (vec2(c % 2, c / 2) + uv) * 0.5;
  float lit = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) lit += texture(u_cascades, vec3(uv + vec2(x, y) * (0.5 * texel), ndc.z));
  float fade = clamp((view_depth - u_sun_shadow.params.y) * u_sun_shadow.params.z, 0.0, 1.0);
  return mix(lit / 9.0, 1.0, fade);
}
#endif

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(u_depth, pixel, 0).r;
  vec3 position = view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, depth);
  vec3 n = gbuffer_decode_normal(texelFetch(u_normal, pixel, 0).xy);
  vec4 ms = texelFetch(u_motion_spec, pixel, 0);
  vec4 albedo_occlusion = texelFetch(u_albedo, pixel, 0);
  vec3 v = normalize(-position);
  vec3 l = u_sun.direction.xyz;
#if SUN_CASCADES
  float shadow = sun_shadow(position, n);
#else
  float shadow = 1.0;
#endif
  vec3 irradiance = u_sun.color.rgb * min(shadow, albedo_occlusion.a);
  vec3 light = irradiance * phong(albedo_occlusion.rgb, ms.w, decode_spec_power(ms.z), n, l, v);
  out_light = gbuffer_encode_accumulation(light, irradiance * max(dot(n, l), 0.0));
}
