#version 460
// Decal volume: the unit cube of one decal (its DecalData by the draw's firstInstance), drawn
// with its back faces so the camera may stand inside the box.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = HALOGEN_SET_DECAL, binding = HALOGEN_BINDING_DECALS, std430) readonly buffer DecalBlock { DecalData u_decals[]; };

layout(location = 0) in vec3 in_position;
layout(location = 0) flat out uint v_decal;

void main() {
  v_decal = gl_InstanceIndex;
  gl_Position = u_decals[gl_InstanceIndex].box_to_clip * vec4(in_position, 1.0);
}
