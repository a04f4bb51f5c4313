#version 460
// The forward pass for transparents (TransparentPass), parts lit by the level's probes: the
// pre-baked light from the object's 8x8 map in the IBL atlas at the surface's view-space normal,
// or with specialization constant 2 its nine coefficients (RendererSettings::ibl_map false), as
// the geometry pass's gbuffer_ibl.frag. PrebakedLight's set is bound as set 4
// (HALOGEN_SET_TRANSPARENT_PREBAKED), after the pass's own two. The body: transparent_main.glsl.
#extension GL_GOOGLE_include_directive : require
#include "material.glsl"

layout(constant_id = 2) const bool kIblSh = false;
#define HALOGEN_IBL_SET HALOGEN_SET_TRANSPARENT_PREBAKED
#include "ibl.glsl"

vec3 prebaked_light(Surface s) { return ibl_light(s.normal); }

#include "transparent_main.glsl"
