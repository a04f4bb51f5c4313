// The forward pass for transparents' fragment shader body (TransparentPass), as in the talk:
// one pass, no shadows, four "uber-lights" per object (chosen by extraction,
// TransparentPart::lights), plus the frame's first sun (unshadowed, or with its cascades:
// kSunShadow) and the pre-baked light: transparent.frag the ambient term, transparent_ibl.frag
// the object's IBL map (separate pipelines, never a branch). The including shader defines
//   vec3 prebaked_light(Surface s)   the light a surface of albedo 1 sends back without the
//                                    real-time lights (as gbuffer_main.glsl's)
// before including it. Drawn back to front over the lit RT0 with premultiplied alpha: the
// diffuse light is scaled by the surface's coverage, its specular highlights and emission are
// not (a clear pane still shows a highlight).
#ifndef HALOGEN_TRANSPARENT_MAIN_GLSL
#define HALOGEN_TRANSPARENT_MAIN_GLSL
#include "local_light.glsl"
// RendererSettings::transparent_sun_shadow: the first sun's cascades shadow the transparents
// (set 3 is the lighting set, for the cascade map). A pipeline of its own, not a branch.
layout(constant_id = 1) const bool kSunShadow = false;
#define HALOGEN_SUN_SHADOW_SET 3
#include "sun_shadow.glsl"

// The frame's local lights in FrameDescription order (the pass's own copy: u_local_lights
// holds what the lighting method needs).
layout(set = HALOGEN_SET_TRANSPARENT, binding = HALOGEN_BINDING_TRANSPARENT_LIGHTS, std430) readonly buffer TransparentLightBlock {
  LocalLightData u_lights[];
};
layout(push_constant) uniform TransparentBlock { layout(offset = 16) TransparentData u_draw; };  // after the draw index

layout(location = 0) out vec4 out_light;

void main() {
  Surface s;
  if (!evaluate_surface(s)) discard;
  vec3 position = fragment_view_position();
  vec3 v = normalize(-position);
  vec3 prebaked = prebaked_light(s);  // as the geometry pass starts RT0 with it
  vec3 diffuse = prebaked * s.albedo * s.occlusion;
  vec3 specular = prebaked * s.spec_intensity * s.occlusion + s.emissive;
  if (u_draw.sun_direction.w > 0.5) {  // scaled by the material's sun occlusion, as the G-buffer's is
    vec3 l = u_draw.sun_direction.xyz;
    float shadow = kSunShadow && u_draw.sun_color.w > 0.5 ? sun_shadow(position, s.normal) : 1.0;
    vec3 e = u_draw.sun_color.rgb * min(shadow, u_material.flags.y);
    diffuse += e * s.albedo * max(dot(s.normal, l), 0.0);
    specular += e * phong(vec3(0.0), s.spec_intensity, s.spec_power, s.normal, l, v);
  }
  for (int i = 0; i < 4; ++i) {
    uint index = u_draw.lights[i];
    if (index == HALOGEN_NO_LIGHT) break;
    vec3 l;
    float distance;
    float attenuation = local_light_attenuation(u_lights[index], position, l, distance);
    if (attenuation <= 0.0) continue;
    vec3 e = u_lights[index].color.rgb * attenuation;
    diffuse += e * s.albedo * max(dot(s.normal, l), 0.0);
    specular += e * phong(vec3(0.0), s.spec_intensity, s.spec_power, s.normal, l, v);
  }
  float a = clamp(s.alpha, 0.0, 1.0);
  // Blended as  rgb' = src + rgb * (1 - a)  (RT0's alpha, the decals' intensity, is kept).
  out_light = vec4(gbuffer_encode_accumulation(diffuse * a + specular, vec3(0.0)).rgb, a);
}
#endif
