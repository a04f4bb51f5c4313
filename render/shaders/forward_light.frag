#version 460
// The forward multi-pass method: one local light (push constant) on one surface, drawn again
// after the geometry pass with depth EQUAL and added into RT0.
#extension GL_GOOGLE_include_directive : require
#include "material.glsl"
#include "local_light.glsl"

layout(push_constant) uniform ForwardLightBlock { layout(offset = 4) uint u_light_index; };  // after the draw index
layout(location = 0) out vec4 out_light;

void main() {
  Surface s;
  if (!evaluate_surface(s)) discard;
  vec3 light = vec3(0.0);
  vec3 irradiance = vec3(0.0);
  add_local_light(u_local_lights[u_light_index], fragment_view_position(), s.normal, s.albedo, s.spec_intensity,
                  s.spec_power, light, irradiance);
  out_light = gbuffer_encode_accumulation(light, irradiance);
}
