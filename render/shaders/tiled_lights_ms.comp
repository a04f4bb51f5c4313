#version 460
#extension GL_GOOGLE_include_directive : require
// Tiled deferred lighting on the talk's multisampled G-buffer: RT0 is RGBA8 sRGB, stored
// through a UNORM view, sample by sample (tiled_lights.glsl).
#define TILED_RT0_FORMAT rgba8
#define TILED_RT0_SRGB 1
#define HALOGEN_MSAA_LOOP 1
#include "tiled_lights.glsl"
