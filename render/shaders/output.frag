#version 460
// Output: the light accumulation decoded from [0..2] into the display image, or one G-buffer
// channel for the debug view. Colour correction, motion blur and the rest of post-processing
// will take the final-image path's place.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 1, binding = 0) uniform sampler2D u_normal;       // RT1
layout(set = 1, binding = 1) uniform sampler2D u_motion_spec;  // RT2
layout(set = 1, binding = 2) uniform sampler2D u_albedo;       // RT3
layout(set = 1, binding = 3) uniform sampler2D u_depth;
layout(set = 1, binding = 7, std140) uniform SunShadowBlock { SunShadowData u_sun_shadow; };
layout(set = 2, binding = 0) uniform sampler2D u_accumulation;  // RT0

layout(push_constant) uniform OutputBlock { uint u_view_mode; };  // GBufferView

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 accum = texelFetch(u_accumulation, p, 0);
  vec3 c;
  switch (u_view_mode) {
    case 1u: c = texelFetch(u_albedo, p, 0).rgb; break;
    case 2u: c = gbuffer_decode_normal(texelFetch(u_normal, p, 0).xy) * 0.5 + 0.5; break;
    case 3u: c = vec3(texelFetch(u_motion_spec, p, 0).b); break;
    case 4u: c = vec3(texelFetch(u_motion_spec, p, 0).a); break;
    case 5u: c = vec3(texelFetch(u_motion_spec, p, 0).rg, 0.5); break;
    case 6u: {
      float d = texelFetch(u_depth, p, 0).r;
      float z = -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
      c = vec3(is_background_depth(d) ? 1.0 : clamp(log2(1.0 + z) / 8.0, 0.0, 1.0));
      break;
    }
    case 7u: c = vec3(texelFetch(u_albedo, p, 0).a); break;
    case 8u: c = vec3(accum.a); break;
    case 9u: {  // the cascade the sun shader picks (same rule: first split beyond the depth)
      float d = texelFetch(u_depth, p, 0).r;
      float z = -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
      int cascade = 0;
      int count = int(u_sun_shadow.params.x);
      while (cascade < count && z > u_sun_shadow.split_far[cascade]) ++cascade;
      const vec3 tint[5] = vec3[5](vec3(1, 0.25, 0.25), vec3(0.25, 1, 0.25), vec3(0.3, 0.45, 1), vec3(1, 1, 0.25), vec3(1));
      c = is_background_depth(d) ? vec3(0.0) : texelFetch(u_albedo, p, 0).rgb * tint[cascade < count ? cascade : 4];
      break;
    }
    default: c = min(gbuffer_decode_accumulation(accum), vec3(1.0)); break;
  }
  out_color = vec4(c, 1.0);
}
