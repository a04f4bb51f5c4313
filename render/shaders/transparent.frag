#version 460
// The forward pass for transparents (TransparentPass), parts without IBL: the ambient term as
// the pre-baked light. The body: transparent_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "material.glsl"

vec3 prebaked_light(Surface s) { return u_view.ambient.rgb; }

#include "transparent_main.glsl"
