#version 460
// The sun without real-time shadows on a multisampled G-buffer, the talk's way: once per
// pixel, looping over its samples (msaa_talk.glsl, sun.glsl).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_post_depth_coverage : require
#define SUN_CASCADES 0
#define HALOGEN_MSAA_LOOP 1
#include "sun.glsl"
