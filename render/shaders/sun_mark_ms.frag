#version 460
// The sun pre-pass's mark, per sample of a multisampled G-buffer (sun_mark_main.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_MSAA 1
#include "sun_mark_main.glsl"
