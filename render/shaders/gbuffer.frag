#version 460
// Geometry pass fragment shader, the ambient term as the pre-baked light (parts without IBL or
// lightmap). The body: gbuffer_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "draw_index.glsl"
#define HALOGEN_FRAGMENT_DRAW u_draw_index
#include "material.glsl"

vec3 prebaked_light(Surface s) { return u_view.ambient.rgb; }
float prebaked_sun_occlusion() { return u_material.flags.y; }

#include "gbuffer_main.glsl"
