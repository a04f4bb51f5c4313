// A glTF metallic-roughness material evaluated at a fragment of the geometry pass's vertex
// shaders (gbuffer.vert, gbuffer_skinned.vert): what the G-buffer stores, and what the forward
// lighting methods shade directly.
#ifndef HALOGEN_MATERIAL_GLSL
#define HALOGEN_MATERIAL_GLSL
#include "common.glsl"

layout(set = HALOGEN_SET_MATERIAL, binding = HALOGEN_BINDING_MATERIAL, std140) uniform MaterialBlock { MaterialData u_material; };
// 0 base colour (sRGB), 1 normal, 2 metallic-roughness (G, B), 3 occlusion (R), 4 emissive (sRGB)
layout(set = HALOGEN_SET_MATERIAL, binding = HALOGEN_BINDING_MATERIAL_TEXTURES) uniform sampler2D u_textures[5];

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec4 v_tangent;
layout(location = 2) in vec2 v_uv;
layout(location = 3) in vec4 v_clip;
layout(location = 4) in vec4 v_prev_clip;
layout(location = 5) flat in uint v_draw;
// The draw's index as the fragment shader reads it: the geometry pass's shaders include
// draw_index.glsl and define this to u_draw_index (uniform for lavapipe, see there) before
// including this file; shaders with a push block of their own use the flat varying.
#ifndef HALOGEN_FRAGMENT_DRAW
#define HALOGEN_FRAGMENT_DRAW v_draw
#endif

struct Surface {
  vec3 normal;  // view space
  vec3 albedo;  // diffuse
  float spec_intensity;
  float spec_power;
  float occlusion;
  vec3 emissive;
  float alpha;  // base colour alpha: coverage (the forward transparent pass blends with it)
};

// False where the alpha mask cuts the fragment away.
bool evaluate_surface(out Surface s) {
  vec4 base = u_material.base_color * texture(u_textures[0], v_uv);
  vec2 mr = texture(u_textures[2], v_uv).gb;
  float metallic = u_material.params.x * mr.y;
  float roughness = u_material.params.y * mr.x;
  s.occlusion = mix(1.0, texture(u_textures[3], v_uv).r, u_material.params.w);
  s.emissive = u_material.emissive.rgb * texture(u_textures[4], v_uv).rgb;

  // Tangent-space normal map -> view space. Back faces of double-sided materials flip N.
  // Collapsed (zero) normals and tangents from degenerate input would normalise to NaN, which
  // poisons every light on the pixel: the normal then faces the camera, the tangent frame is
  // any frame around it (docs/STABILITY.md "Degenerate geometry").
  vec3 n = dot(v_normal, v_normal) > 1e-20 ? normalize(v_normal) : vec3(0.0, 0.0, 1.0);
  vec3 t_raw = v_tangent.xyz - n * dot(n, v_tangent.xyz);
  vec3 t = dot(t_raw, t_raw) > 1e-20 ? normalize(t_raw) : normalize(cross(n, abs(n.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0)));
  vec3 b = cross(n, t) * v_tangent.w;
  vec3 tn = texture(u_textures[1], v_uv).xyz * 2.0 - 1.0;
  tn.xy *= u_material.params.z;
  // Without a normal map, the 8-bit "flat" texel (128, 128, 255) would tilt N by 0.004.
  s.normal = u_material.flags.z > 0.5 ? normalize(mat3(t, b, n) * tn) : n;
  if (!gl_FrontFacing) s.normal = -s.normal;

  s.albedo = material_albedo(base.rgb, metallic);
  s.spec_intensity = material_spec_intensity(base.rgb, metallic);
  s.spec_power = material_spec_power(roughness);
  s.alpha = base.a;
  return !(u_material.flags.x > 0.0 && base.a < u_material.flags.x);
}

// The fragment's view-space position, rebuilt from its window position and depth exactly as
// the deferred light passes rebuild it from the depth buffer.
vec3 fragment_view_position() { return view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, gl_FragCoord.z); }
#endif
