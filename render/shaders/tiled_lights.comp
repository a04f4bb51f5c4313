#version 460
#extension GL_GOOGLE_include_directive : require
// Tiled deferred lighting, the talk's G-buffer: RT0 is RGBA8 sRGB, stored through a UNORM view.
#define TILED_RT0_FORMAT rgba8
#define TILED_RT0_SRGB 1
#include "tiled_lights.glsl"
