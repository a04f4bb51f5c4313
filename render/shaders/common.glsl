// Included by every Halogen shader: the shared C++/GLSL definitions and set 0 (per view).
#ifndef HALOGEN_COMMON_GLSL
#define HALOGEN_COMMON_GLSL
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/shader_interface.h"
#include "halogen/render/shared/bindings.h"

layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_VIEW, std140) uniform ViewBlock { ViewData u_view; };

// The renderer's precision (RendererDesc::precision), fixed per pipeline: false the talk's
// packing, true the reference mode's (gbuffer_encoding.h). Shaders go through the functions
// below, never the packing directly.
layout(constant_id = 0) const bool kReferencePrecision = false;

// Normals are octahedral in both precisions (RG16F or RG32F): the talk's X/Y with z rebuilt
// loses every normal facing away from the view axis (docs/STABILITY.md "Normals").
vec2 gbuffer_encode_normal(vec3 n) { return encode_normal_octahedral(n); }
vec3 gbuffer_decode_normal(vec2 e) { return decode_normal_octahedral(e); }
vec4 gbuffer_encode_accumulation(vec3 light, vec3 irradiance) {
  return kReferencePrecision ? encode_accumulation_reference(light, irradiance) : encode_accumulation(light, irradiance);
}
vec3 gbuffer_decode_accumulation(vec4 stored) { return kReferencePrecision ? stored.rgb : decode_accumulation(stored); }
// The stored depth of the far plane (what the depth buffer is cleared to): 1, or 0 reversed.
float far_stored_depth() { return kReferencePrecision ? 0.0 : 1.0; }
bool is_background_depth(float stored) { return kReferencePrecision ? stored <= 0.0 : stored >= 1.0; }
bool gbuffer_is_weapon_depth(float stored) {
  return kReferencePrecision ? is_weapon_depth_reference(stored) : is_weapon_depth(stored);
}
float gbuffer_world_depth(float stored) {
  return kReferencePrecision ? world_depth_from_stored_reference(stored) : world_depth_from_stored(stored);
}
float gbuffer_weapon_depth(float stored) {
  return kReferencePrecision ? weapon_depth_from_stored_reference(stored) : weapon_depth_from_stored(stored);
}

// View-space position of the pixel at `uv` (0..1, top-left origin) with stored depth `stored`:
// the weapon view-model's projection in its part of the range, the world's in the rest.
vec3 view_position_from_depth(vec2 uv, float stored) {
  return gbuffer_is_weapon_depth(stored) ? view_position_from_depth(u_view.inv_weapon_proj, uv, gbuffer_weapon_depth(stored))
                                         : view_position_from_depth(u_view.inv_proj, uv, gbuffer_world_depth(stored));
}

// set 0, binding 2 (the tiled and forward lighting methods): every local light of the frame.
layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_LOCAL_LIGHTS, std430) readonly buffer LocalLightBlock { LocalLightData u_local_lights[]; };
#endif
