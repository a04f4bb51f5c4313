#version 460
// Point and spot lights (local_light_main.glsl).
#extension GL_GOOGLE_include_directive : require
#include "local_light_main.glsl"
