#version 460
#extension GL_GOOGLE_include_directive : require
// Tiled deferred lighting on the reference mode's multisampled G-buffer: RT0 is RGBA16F.
#define TILED_RT0_FORMAT rgba16f
#define TILED_RT0_SRGB 0
#define HALOGEN_MSAA_LOOP 1
#include "tiled_lights.glsl"
