// One point or spot light's distance and cone attenuation at a view-space position, shared by
// every lighting method (the deferred light passes, tiled compute, forward): the same light
// gives the same value whichever shades it.
#ifndef HALOGEN_LOCAL_LIGHT_GLSL
#define HALOGEN_LOCAL_LIGHT_GLSL
#include "common.glsl"

// `l`: the unit vector towards the light; `distance` to it.
float local_light_attenuation(LocalLightData light, vec3 position, out vec3 l, out float distance) {
  vec3 to_light = light.position_radius.xyz - position;
  distance = length(to_light);
  l = to_light / max(distance, 1e-6);
  float attenuation = light_attenuation(distance, light.position_radius.w);
  if (light.params.y > 0.5)
    attenuation *= spot_falloff(dot(-l, light.direction_cos_outer.xyz), light.direction_cos_outer.w, light.params.x);
  return attenuation;
}

// Adds one unshadowed light's Phong term and irradiance (the tiled and forward methods).
void add_local_light(LocalLightData light, vec3 position, vec3 n, vec3 albedo, float spec_intensity,
                     float spec_power, inout vec3 sum, inout vec3 irradiance) {
  vec3 l;
  float distance;
  float attenuation = local_light_attenuation(light, position, l, distance);
  if (attenuation <= 0.0) return;
  vec3 e = light.color.rgb * attenuation;
  sum += e * phong(albedo, spec_intensity, spec_power, n, l, normalize(-position));
  irradiance += e * max(dot(n, l), 0.0);
}
#endif
