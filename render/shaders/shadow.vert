#version 460
#extension GL_GOOGLE_include_directive : require
#include "halogen/render/shared/bindings.h"
// Shadow map pass: depth only, object -> light clip per draw (the pushed draw index).
layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_DRAWS, std430) readonly buffer ShadowDrawBlock { mat4 u_object_to_light_clip[]; };
#include "draw_index.glsl"
layout(location = 0) in vec3 in_position;

void main() { gl_Position = u_object_to_light_clip[u_draw_index] * vec4(in_position, 1.0); }
