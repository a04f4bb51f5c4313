// Image-based lighting from the objects' maps (render/ibl.h, docs/RENDERING.md "Pre-baked
// light"): the bindings of PrebakedLight's set and the two lookups, the talk's 8x8 map in the
// IBL atlas and the comparison's nine SH coefficients. Included by gbuffer_ibl.frag (the set at
// HALOGEN_SET_PREBAKED) and transparent_ibl.frag (HALOGEN_SET_TRANSPARENT_PREBAKED), which
// define HALOGEN_IBL_SET first, and kIblSh (specialization constant 2) before including it.
#ifndef HALOGEN_IBL_GLSL
#define HALOGEN_IBL_GLSL

layout(set = HALOGEN_IBL_SET, binding = HALOGEN_BINDING_IBL_ATLAS) uniform sampler2D u_ibl_atlas;
layout(set = HALOGEN_IBL_SET, binding = HALOGEN_BINDING_IBL_SH, std430) readonly buffer IblShBlock { vec4 u_ibl_sh[]; };
layout(set = HALOGEN_IBL_SET, binding = HALOGEN_BINDING_PREBAKED_DRAWS, std430) readonly buffer PrebakedDrawBlock { uvec2 u_prebaked_draws[]; };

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

// The draw's map (DrawPart::ibl, per draw in the set) at view-space normal n.
vec3 ibl_light(vec3 n) {
  uint map = u_prebaked_draws[HALOGEN_FRAGMENT_DRAW].x;
  return kIblSh ? ibl_sh_light(map, n) : ibl_map_light(map, n);
}
#endif
