#version 460
// Decals (decal_main.glsl).
#extension GL_GOOGLE_include_directive : require
#include "decal_main.glsl"
