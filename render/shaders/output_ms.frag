#version 460
// Output of a multisampled frame, resolved after the tone map: each of RT0's samples decoded
// and clamped to display light, then averaged (output_main.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_RESOLVE_AFTER_TONE_MAP 1
#include "output_main.glsl"
