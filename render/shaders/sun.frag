#version 460
// The sun without real-time shadows (see sun.glsl).
#extension GL_GOOGLE_include_directive : require
#define SUN_CASCADES 0
#include "sun.glsl"
