#version 460
// Light volume (unit sphere or cone) placed by the light's push constants.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(push_constant) uniform LightBlock { LocalLightData u_light; };
layout(location = 0) in vec3 in_position;

void main() { gl_Position = u_light.volume_to_clip * vec4(in_position, 1.0); }
