#version 460
#extension GL_GOOGLE_include_directive : require
// Tiled deferred lighting's cull on a multisampled G-buffer: the tile's box over every sample.
#define HALOGEN_MSAA_LOOP 1
#include "tiled_cull_main.glsl"
