// Output: the light accumulation decoded from [0..2] into the display image, or one G-buffer
// channel for the debug view. With post-processing on, the post pass writes the display instead.
// The body of output.frag and, for a multisampled frame resolved after the tone map,
// output_ms.frag (HALOGEN_RESOLVE_AFTER_TONE_MAP: the final image from RT0's samples).
#include "common.glsl"

#include "gbuffer_set.glsl"
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_SUN_SHADOW, std140) uniform SunShadowBlock { SunShadowData u_sun_shadow; };
layout(set = HALOGEN_SET_OUTPUT, binding = HALOGEN_BINDING_ACCUMULATION) uniform sampler2D u_accumulation;  // RT0
#ifdef HALOGEN_RESOLVE_AFTER_TONE_MAP
layout(set = HALOGEN_SET_OUTPUT, binding = HALOGEN_BINDING_ACCUMULATION_MS) uniform sampler2DMS u_accumulation_ms;  // RT0's samples
#endif

// GBufferView: one pipeline per view (OutputPass::pipeline), so the switch folds to one case.
layout(constant_id = 1) const uint kViewMode = HALOGEN_VIEW_FINAL;  // id 0: kReferencePrecision

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 accum = texelFetch(u_accumulation, p, 0);
  vec3 c;
  switch (kViewMode) {
    case HALOGEN_VIEW_ALBEDO: c = texelFetch(u_albedo, p, 0).rgb; break;
    case HALOGEN_VIEW_NORMALS: c = gbuffer_decode_normal(texelFetch(u_normal, p, 0).xy) * 0.5 + 0.5; break;
    case HALOGEN_VIEW_SPEC_POWER: c = vec3(texelFetch(u_motion_spec, p, 0).b); break;
    case HALOGEN_VIEW_SPEC_INTENSITY: c = vec3(texelFetch(u_motion_spec, p, 0).a); break;
    case HALOGEN_VIEW_MOTION: c = vec3(texelFetch(u_motion_spec, p, 0).rg, 0.5); break;
    case HALOGEN_VIEW_DEPTH: {
      float d = texelFetch(u_depth, p, 0).r;
      float z = -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
      c = vec3(is_background_depth(d) ? 1.0 : clamp(log2(1.0 + z) / 8.0, 0.0, 1.0));
      break;
    }
    case HALOGEN_VIEW_SUN_OCCLUSION: c = vec3(texelFetch(u_albedo, p, 0).a); break;
    case HALOGEN_VIEW_INTENSITY: c = vec3(accum.a); break;
    case HALOGEN_VIEW_CASCADES: {  // the cascade the sun shader picks (same rule: first split beyond the depth)
      float d = texelFetch(u_depth, p, 0).r;
      float z = -view_position_from_depth(gl_FragCoord.xy * u_view.viewport.zw, d).z;
      int cascade = 0;
      int count = int(u_sun_shadow.params.x);
      while (cascade < count && z > u_sun_shadow.split_far[cascade]) ++cascade;
      const vec3 tint[5] = vec3[5](vec3(1, 0.25, 0.25), vec3(0.25, 1, 0.25), vec3(0.3, 0.45, 1), vec3(1, 1, 0.25), vec3(1));
      c = is_background_depth(d) ? vec3(0.0) : texelFetch(u_albedo, p, 0).rgb * tint[cascade < count ? cascade : 4];
      break;
    }
    default:  // HALOGEN_VIEW_FINAL
#ifdef HALOGEN_RESOLVE_AFTER_TONE_MAP
      // Each sample through the tone map, then their mean (RendererSettings::msaa_resolve_after_tone_map).
      c = vec3(0.0);
      for (int s = 0; s < textureSamples(u_accumulation_ms); ++s)
        c += min(gbuffer_decode_accumulation(texelFetch(u_accumulation_ms, p, s)), vec3(1.0));
      c /= float(textureSamples(u_accumulation_ms));
#else
      c = min(gbuffer_decode_accumulation(accum), vec3(1.0));
#endif
      break;
  }
  out_color = vec4(c, 1.0);
}
