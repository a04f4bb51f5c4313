#version 460
// Decals, per sample of a multisampled G-buffer (decal_main.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_MSAA 1
#include "decal_main.glsl"
