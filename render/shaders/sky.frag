#version 460
// The background, drawn in the lighting pass on pixels no geometry covered (the full-screen
// triangle lies on the far plane and is depth-tested EQUAL against the cleared depth): a
// gradient from the horizon up to the zenith and down to the ground, and the sun's disc.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(push_constant) uniform SkyBlock { SkyData u_sky; };

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  vec3 view_dir = normalize(view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, far_stored_depth()));
  vec3 dir = normalize(transpose(mat3(u_view.view)) * view_dir);  // world space
  float up = dir.y;
  vec3 c = up >= 0.0 ? mix(u_sky.horizon.rgb, u_sky.zenith.rgb, sqrt(up))
                     : mix(u_sky.horizon.rgb, u_sky.ground.rgb, sqrt(-up));
  float cos_sun = dot(dir, u_sky.sun_direction.xyz);
  float edge = u_sky.sun_direction.w;  // cos(disc radius)
  if (edge <= 1.0) c += u_sky.sun_color.rgb * smoothstep(edge - 0.0005, edge + 0.0005, cos_sun);
  out_color = gbuffer_encode_accumulation(c, vec3(0.0));  // no surface: no irradiance
}
