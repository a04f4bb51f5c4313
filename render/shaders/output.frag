#version 460
// Output: the light accumulation decoded from [0..2] into the display image, or one G-buffer
// channel for the debug view (output_main.glsl).
#extension GL_GOOGLE_include_directive : require
#include "output_main.glsl"
