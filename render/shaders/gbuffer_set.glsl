// The G-buffer as the light passes, the output and the tiled shaders sample it: set 1, bindings
// 0..3 of the lighting set (and of the tiled set, which keeps the same numbers: bindings.h).
#ifndef HALOGEN_GBUFFER_SET_GLSL
#define HALOGEN_GBUFFER_SET_GLSL
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_NORMAL) uniform sampler2D u_normal;            // RT1
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_MOTION_SPEC) uniform sampler2D u_motion_spec;  // RT2
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_ALBEDO) uniform sampler2D u_albedo;            // RT3
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_GBUFFER_DEPTH) uniform sampler2D u_depth;
#endif
