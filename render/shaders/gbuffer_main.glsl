// The geometry pass's fragment shader body (gbuffer.frag: the ambient term; gbuffer_ibl.frag:
// image-based lighting): writes the four render targets of the talk's G-buffer and starts the
// light accumulation with the pre-baked terms. The including shader defines
//   vec3 prebaked_light(Surface s)   the light a surface of albedo 1 sends back without the
//                                    real-time lights (what the ambient term stands for)
//   float prebaked_sun_occlusion()   what the sun pass may use of the sun here (RT3.a): the
//                                    lightmap's texel, or the material's constant
// before including it. With the forward single-pass method (specialization constant 1) it also
// shades every local light of the draw's list here, the G-buffer still written for the sun, the
// decals and the debug views.
#ifndef HALOGEN_GBUFFER_MAIN_GLSL
#define HALOGEN_GBUFFER_MAIN_GLSL
#include "local_light.glsl"

layout(constant_id = 1) const bool kForwardLights = false;
// False for materials without an alpha mask (GeometryPass): the shader then has no discard, and
// lavapipe runs the depth test before it rather than after (a shader that may discard while the
// pass writes stencil gets the late test: every hidden fragment shaded).
layout(constant_id = 3) const bool kAlphaMask = true;
// Per draw d: [2d] the first entry of its light list, [2d + 1] its length; the lists follow,
// indices into u_local_lights.
layout(set = HALOGEN_SET_FRAME, binding = HALOGEN_BINDING_FORWARD_LISTS, std430) readonly buffer ForwardListBlock { uint u_forward_lists[]; };

layout(location = 0) out vec4 out_accumulation;  // RT0
layout(location = 1) out vec2 out_normal;        // RT1
layout(location = 2) out vec4 out_motion_spec;   // RT2
layout(location = 3) out vec4 out_albedo;        // RT3

void main() {
  Surface s;
  if (!evaluate_surface(s) && kAlphaMask) discard;
  vec2 uv_now = v_clip.xy / v_clip.w * 0.5;
  vec2 uv_prev = v_prev_clip.xy / v_prev_clip.w * 0.5;

  // Pre-baked light: on the diffuse albedo, a constant specular term, incandescence.
  vec3 prebaked = prebaked_light(s);
  vec3 light = prebaked * (s.albedo + vec3(s.spec_intensity)) * s.occlusion + s.emissive;
  vec3 irradiance = prebaked * s.occlusion;
  if (kForwardLights) {
    vec3 position = fragment_view_position();
    uint first = u_forward_lists[2 * HALOGEN_FRAGMENT_DRAW];
    uint count = u_forward_lists[2 * HALOGEN_FRAGMENT_DRAW + 1];
    for (uint i = 0; i < count; ++i)
      add_local_light(u_local_lights[u_forward_lists[first + i]], position, s.normal, s.albedo, s.spec_intensity,
                      s.spec_power, light, irradiance);
  }
  out_accumulation = gbuffer_encode_accumulation(light, irradiance);
  out_normal = gbuffer_encode_normal(s.normal);
  out_motion_spec = vec4(encode_motion(uv_now - uv_prev), encode_spec_power(s.spec_power), s.spec_intensity);
  out_albedo = vec4(s.albedo, prebaked_sun_occlusion());
}
#endif
