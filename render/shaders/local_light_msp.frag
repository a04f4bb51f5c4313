#version 460
// Point and spot lights on a multisampled G-buffer, once per pixel whose samples agree (the
// stencil's edge bit clear): sample 0's G-buffer at sample 0's position (local_light_main.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_MSAA_PIXEL 1
#include "local_light_main.glsl"
