#version 460
// Geometry pass fragment shader for parts lit by the level's probes (render/ibl.h, docs/
// RENDERING.md "Pre-baked light"): the pre-baked light at the surface's view-space normal from
// its object's 8x8 map in the IBL atlas (the talk's), or with specialization constant 2 from
// its nine SH coefficients evaluated here (the comparison: RendererSettings::ibl_map false).
// The body: gbuffer_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "material.glsl"

layout(constant_id = 2) const bool kIblSh = false;
layout(set = HALOGEN_SET_PREBAKED, binding = HALOGEN_BINDING_IBL_ATLAS) uniform sampler2D u_ibl_atlas;
layout(set = HALOGEN_SET_PREBAKED, binding = HALOGEN_BINDING_IBL_SH, std430) readonly buffer IblShBlock { vec4 u_ibl_sh[]; };
layout(set = HALOGEN_SET_PREBAKED, binding = HALOGEN_BINDING_PREBAKED_DRAWS, std430) readonly buffer PrebakedDrawBlock { uvec2 u_prebaked_draws[]; };

// sh_cosine_mean (render/sh.cpp): the nine coefficients, band weights 1, 2/3, 1/4.
vec3 ibl_sh_light(uint map, vec3 n) {
  uint b = map * 9u;
  vec3 v = u_ibl_sh[b].rgb * 0.282094792;
  v += (2.0 / 3.0) * 0.488602512 * (u_ibl_sh[b + 1u].rgb * n.y + u_ibl_sh[b + 2u].rgb * n.z + u_ibl_sh[b + 3u].rgb * n.x);
  v += 0.25 * (u_ibl_sh[b + 4u].rgb * (1.092548431 * n.x * n.y) + u_ibl_sh[b + 5u].rgb * (1.092548431 * n.y * n.z) +
               u_ibl_sh[b + 6u].rgb * (0.315391565 * (3.0 * n.z * n.z - 1.0)) +
               u_ibl_sh[b + 7u].rgb * (1.092548431 * n.x * n.z) + u_ibl_sh[b + 8u].rgb * (0.546274215 * (n.x * n.x - n.y * n.y)));
  return max(v, vec3(0.0));
}

// sample_ibl_map (render/ibl.cpp): octahedral texel space, clamped to the tile's own centres.
vec3 ibl_map_light(uint map, vec3 n) {
  vec2 t = clamp((encode_normal_octahedral(n) * 0.5 + 0.5) * 8.0 - 0.5, vec2(0.0), vec2(7.0));
  vec2 tile = vec2(float(map % HALOGEN_IBL_ATLAS_TILES_PER_ROW), float(map / HALOGEN_IBL_ATLAS_TILES_PER_ROW)) * 8.0;
  vec2 size = vec2(textureSize(u_ibl_atlas, 0));
  return texture(u_ibl_atlas, (tile + t + 0.5) / size).rgb * 2.0;  // range [0..2]
}

vec3 prebaked_light(Surface s) {
  uint map = u_prebaked_draws[v_draw].x;
  return kIblSh ? ibl_sh_light(map, s.normal) : ibl_map_light(map, s.normal);
}

float prebaked_sun_occlusion() { return u_material.flags.y; }

#include "gbuffer_main.glsl"
