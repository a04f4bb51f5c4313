#version 460
// The sun pre-pass's mark (sun_mark_main.glsl).
#extension GL_GOOGLE_include_directive : require
#include "sun_mark_main.glsl"
