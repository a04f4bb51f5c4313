#version 460
#extension GL_GOOGLE_include_directive : require
#include "halogen/render/shared/bindings.h"
// Shadow map pass: depth only, object -> light clip per draw (firstInstance indexes the draws).
layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_DRAWS, std430) readonly buffer ShadowDrawBlock { mat4 u_object_to_light_clip[]; };
layout(location = 0) in vec3 in_position;

void main() { gl_Position = u_object_to_light_clip[gl_InstanceIndex] * vec4(in_position, 1.0); }
