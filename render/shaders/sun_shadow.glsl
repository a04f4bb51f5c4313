// The sun's cascaded shadow at a view-space position: sun.glsl (the deferred sun) and
// transparent.frag (RendererSettings::transparent_sun_shadow) include it, after defining
// HALOGEN_SUN_SHADOW_SET, the set their pipeline layout has the lighting set's cascade map and
// SunShadowData in.
#ifndef HALOGEN_SUN_SHADOW_GLSL
#define HALOGEN_SUN_SHADOW_GLSL
#include "common.glsl"

layout(set = HALOGEN_SUN_SHADOW_SET, binding = HALOGEN_BINDING_CASCADE_MAP) uniform sampler2DShadow u_cascades;  // 2x2 tiles of 512x512
layout(set = HALOGEN_SUN_SHADOW_SET, binding = HALOGEN_BINDING_SUN_SHADOW, std140) uniform SunShadowBlock { SunShadowData u_sun_shadow; };

// 1 lit .. 0 shadowed. The cascade is the first whose split lies beyond the pixel's view depth;
// 3x3 PCF taps (each a hardware 2x2 compare) stay inside the cascade's tile.
float sun_shadow(vec3 position, vec3 n) {
  float view_depth = -position.z;
  int count = int(u_sun_shadow.params.x);
  int c = 0;
  while (c < count && view_depth > u_sun_shadow.split_far[c]) ++c;
  if (c >= count) return 1.0;
  vec3 p = position + n * u_sun_shadow.normal_offset[c];
  // The cascade's matrix picked from the four by constant index, not u_sun_shadow.
  // view_to_cascade_clip[c]: lavapipe loads a constant index once per batch and would gather a
  // per-pixel one, component by component (docs/RENDERING.md "Loads lavapipe cannot prove
  // uniform"). The same matrix, so the same bits.
  mat4 to_clip = u_sun_shadow.view_to_cascade_clip[0];
  if (c == 1) to_clip = u_sun_shadow.view_to_cascade_clip[1];
  if (c == 2) to_clip = u_sun_shadow.view_to_cascade_clip[2];
  if (c == 3) to_clip = u_sun_shadow.view_to_cascade_clip[3];
  vec3 ndc = (to_clip * vec4(p, 1.0)).xyz;
  float texel = u_sun_shadow.params.w;  // one texel of a cascade tile
  vec2 uv = clamp(ndc.xy * 0.5 + 0.5, vec2(2.0 * texel), vec2(1.0 - 2.0 * texel));
  uv = (vec2(c % 2, c / 2) + uv) * 0.5;
  float lit = 0.0;
  float fade = clamp((view_depth - u_sun_shadow.params.y) * u_sun_shadow.params.z, 0.0, 1.0);
#if defined(HALOGEN_MSAA) || defined(HALOGEN_MSAA_LOOP)
  // Per sample on an edge: the talk's alternating taps (local_light_main.glsl).
  int stride = max(int(u_view.options.y), 1), taken = 0;
  for (int t = gbuffer_first_tap() % stride; t < 9; t += stride, ++taken)
    lit += texture(u_cascades, vec3(uv + vec2(t % 3 - 1, t / 3 - 1) * (0.5 * texel), ndc.z));
  return mix(lit / float(max(taken, 1)), 1.0, fade);
#else
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) lit += texture(u_cascades, vec3(uv + vec2(x, y) * (0.5 * texel), ndc.z));
  return mix(lit / 9.0, 1.0, fade);
#endif
}
#endif
