#version 460
// The sun with its cascaded shadow maps (see sun.glsl).
#extension GL_GOOGLE_include_directive : require
#define SUN_CASCADES 1
#include "sun.glsl"
