#version 460
// The sun with its cascaded shadow maps on a multisampled G-buffer, the talk's way: once per
// pixel, looping over its samples, their shadow taps alternated (msaa_talk.glsl, sun.glsl).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_post_depth_coverage : require
#define SUN_CASCADES 1
#define HALOGEN_MSAA_LOOP 1
#include "sun.glsl"
