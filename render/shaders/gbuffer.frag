#version 460
// Geometry pass fragment shader: writes the four render targets of the talk's G-buffer and
// starts the light accumulation with the pre-baked terms (ambient, emissive).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 1, binding = 0, std140) uniform MaterialBlock { MaterialData u_material; };
// 0 base colour (sRGB), 1 normal, 2 metallic-roughness (G, B), 3 occlusion (R), 4 emissive (sRGB)
layout(set = 1, binding = 1) uniform sampler2D u_textures[5];

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec4 v_tangent;
layout(location = 2) in vec2 v_uv;
layout(location = 3) in vec4 v_clip;
layout(location = 4) in vec4 v_prev_clip;

layout(location = 0) out vec4 out_accumulation;  // RT0
layout(location = 1) out vec2 out_normal;        // RT1
layout(location = 2) out vec4 out_motion_spec;   // RT2
layout(location = 3) out vec4 out_albedo;        // RT3

void main() {
  vec4 base = u_material.base_color * texture(u_textures[0], v_uv);
  if (u_material.flags.x > 0.0 && base.a < u_material.flags.x) discard;
  vec2 mr = texture(u_textures[2], v_uv).gb;
  float metallic = u_material.params.x * mr.y;
  float roughness = u_material.params.y * mr.x;
  float occlusion = mix(1.0, texture(u_textures[3], v_uv).r, u_material.params.w);
  vec3 emissive = u_material.emissive.rgb * texture(u_textures[4], v_uv).rgb;

  // Tangent-space normal map -> view space. Back faces of double-sided materials flip N.
  vec3 n = normalize(v_normal);
  vec3 t = normalize(v_tangent.xyz - n * dot(n, v_tangent.xyz));
  vec3 b = cross(n, t) * v_tangent.w;
  vec3 tn = texture(u_textures[1], v_uv).xyz * 2.0 - 1.0;
  tn.xy *= u_material.params.z;
  // Without a normal map, the 8-bit "flat" texel (128, 128, 255) would tilt N by 0.004.
  vec3 normal = u_material.flags.z > 0.5 ? normalize(mat3(t, b, n) * tn) : n;
  if (!gl_FrontFacing) normal = -normal;

  vec3 albedo = material_albedo(base.rgb, metallic);
  float spec_intensity = material_spec_intensity(base.rgb, metallic);
  float spec_power = material_spec_power(roughness);

  vec2 uv_now = v_clip.xy / v_clip.w * 0.5;
  vec2 uv_prev = v_prev_clip.xy / v_prev_clip.w * 0.5;

  // Pre-baked light: ambient on the diffuse albedo, a constant specular term, incandescence.
  // Lightmaps (static) and IBL (dynamic) will add to `prebaked` here.
  vec3 prebaked = u_view.ambient.rgb * (albedo + vec3(spec_intensity)) * occlusion;
  out_accumulation = gbuffer_encode_accumulation(prebaked + emissive, u_view.ambient.rgb * occlusion);
  out_normal = gbuffer_encode_normal(normal);
  out_motion_spec = vec4(encode_motion(uv_now - uv_prev), encode_spec_power(spec_power), spec_intensity);
  out_albedo = vec4(albedo, u_material.flags.y);
}
