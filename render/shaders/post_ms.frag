#version 460
// The post pass on a multisampled frame, resolved after the tone map (post_main.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_RESOLVE_AFTER_TONE_MAP 1
#include "post_main.glsl"
