#version 460
// Geometry pass fragment shader for lightmapped parts (docs/RENDERING.md "Lightmaps"): the
// pre-baked light and the sun occlusion per texel from the scene's lightmap pages, in the
// talk's YUV BC3 form (specialization constant 2; lightmap_texture.h: Y / 2 in alpha, chroma as
// ratios to Y in R and G, sun occlusion in B) or as half floats (RGB light, A sun occlusion).
// The body: gbuffer_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "draw_index.glsl"
#define HALOGEN_FRAGMENT_DRAW u_draw_index
#include "material.glsl"

layout(constant_id = 2) const bool kLightmapYuv = true;
layout(set = HALOGEN_SET_PREBAKED, binding = HALOGEN_BINDING_LIGHTMAP_PAGES) uniform sampler2DArray u_lightmap;
layout(location = 6) in vec3 v_lightmap;

vec4 lightmap_texel() { return texture(u_lightmap, v_lightmap); }

// lightmap_from_yuv (render/data/src/lightmap_texture.cpp).
vec3 prebaked_light(Surface s) {
  vec4 e = lightmap_texel();
  if (!kLightmapYuv) return e.rgb;
  float y = e.a * 2.0;
  float co = y * (e.r * 4.0 - 2.0), cg = y * (e.g * 2.0 - 1.0);
  return max(vec3(y + co - cg, y + cg, y - co - cg), vec3(0.0));
}
float prebaked_sun_occlusion() { return kLightmapYuv ? lightmap_texel().b : lightmap_texel().a; }

#include "gbuffer_main.glsl"
