#version 460
// Point and spot lights on a multisampled G-buffer: per sample, each its own G-buffer texel at
// its own position (local_light_main.glsl, gbuffer_set.glsl).
#extension GL_GOOGLE_include_directive : require
#define HALOGEN_MSAA 1
#include "local_light_main.glsl"
