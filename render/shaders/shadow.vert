#version 460
// Shadow map pass: depth only, object -> light clip per draw (firstInstance indexes the draws).
layout(set = 0, binding = 1, std430) readonly buffer ShadowDrawBlock { mat4 u_object_to_light_clip[]; };
layout(location = 0) in vec3 in_position;

void main() { gl_Position = u_object_to_light_clip[gl_InstanceIndex] * vec4(in_position, 1.0); }
