#version 460
// Point and spot lights on a multisampled G-buffer, the talk's way (MsaaLighting::talk): once
// per pixel, looping over its samples (msaa_talk.glsl, local_light_main.glsl).
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_post_depth_coverage : require
#define HALOGEN_MSAA_LOOP 1
#include "local_light_main.glsl"
