#version 460
// The sun with its cascaded shadow maps on a multisampled G-buffer, once per pixel whose samples agree (see sun.glsl).
#extension GL_GOOGLE_include_directive : require
#define SUN_CASCADES 1
#define HALOGEN_MSAA_PIXEL 1
#include "sun.glsl"
