// The sun (directional light), included by sun.frag and sun_cascades.frag (and their _ms
// variants, per sample of a multisampled G-buffer): full-screen,
// Phong, added into the light accumulation (RT0), scaled by min(real-time shadow from the
// cascades, the G-buffer's sun occlusion). Two pipelines rather than a branch: lavapipe runs
// both sides of a uniform branch, and the cascade lookup would cost every unshadowed sun.
#include "common.glsl"

#include "gbuffer_set.glsl"
#define HALOGEN_SUN_SHADOW_SET HALOGEN_SET_LIGHTING

layout(push_constant) uniform SunBlock { SunLightData u_sun; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_light;

#if SUN_CASCADES
#include "sun_shadow.glsl"
#endif

// The sun at the pixel's G-buffer texel (gbuffer_fetch.glsl: the pixel, or the sample being
// lit), encoded for RT0.
bool light_texel(ivec2 pixel, out vec4 result) {
  float depth = gbuffer_depth(pixel);
  vec3 position = view_position_from_depth(gbuffer_frag_coord() * u_view.viewport.zw, depth);
  vec3 n = gbuffer_decode_normal(gbuffer_fetch(u_normal, pixel).xy);
  vec4 ms = gbuffer_fetch(u_motion_spec, pixel);
  vec4 albedo_occlusion = gbuffer_fetch(u_albedo, pixel);
  vec3 v = normalize(-position);
  vec3 l = u_sun.direction.xyz;
#if SUN_CASCADES
  float shadow = sun_shadow(position, n);
#else
  float shadow = 1.0;
#endif
  vec3 irradiance = u_sun.color.rgb * min(shadow, albedo_occlusion.a);
  vec3 light = irradiance * phong(albedo_occlusion.rgb, ms.w, decode_spec_power(ms.z), n, l, v);
  result = gbuffer_encode_accumulation(light, irradiance * max(dot(n, l), 0.0));
  return true;
}

#ifdef HALOGEN_MSAA_LOOP
#include "msaa_talk.glsl"
#else
void main() { light_texel(ivec2(gl_FragCoord.xy), out_light); }
#endif
