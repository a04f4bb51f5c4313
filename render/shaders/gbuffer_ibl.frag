#version 460
// Geometry pass fragment shader for parts lit by the level's probes (render/ibl.h, docs/
// RENDERING.md "Pre-baked light"): the pre-baked light at the surface's view-space normal from
// its object's 8x8 map in the IBL atlas (the talk's), or with specialization constant 2 from
// its nine SH coefficients evaluated here (the comparison: RendererSettings::ibl_map false).
// The lookups: ibl.glsl; the body: gbuffer_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "draw_index.glsl"
#define HALOGEN_FRAGMENT_DRAW u_draw_index
#include "material.glsl"

layout(constant_id = 2) const bool kIblSh = false;
#define HALOGEN_IBL_SET HALOGEN_SET_PREBAKED
#include "ibl.glsl"

vec3 prebaked_light(Surface s) { return ibl_light(s.normal); }

float prebaked_sun_occlusion() { return u_material.flags.y; }

#include "gbuffer_main.glsl"
