#version 460
// The sun with its cascaded shadow maps, per sample of a multisampled G-buffer (see sun.glsl).
#extension GL_GOOGLE_include_directive : require
#define SUN_CASCADES 1
#define HALOGEN_MSAA 1
#include "sun.glsl"
