#version 460
// The sun without real-time shadows, per sample of a multisampled G-buffer (see sun.glsl).
#extension GL_GOOGLE_include_directive : require
#define SUN_CASCADES 0
#define HALOGEN_MSAA 1
#include "sun.glsl"
