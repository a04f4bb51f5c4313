// Point and spot lights: runs on the pixels the stencil marked inside the light volume, reads
// and unpacks the G-buffer, rebuilds the position from depth, adds Phong into RT0. Included by
// local_light.frag and, per sample of a multisampled G-buffer, local_light_ms.frag.
#include "local_light.glsl"

#include "gbuffer_set.glsl"
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_SHADOW_MAP) uniform sampler2DShadow u_shadow_map;  // hardware depth compare
layout(set = HALOGEN_SET_LIGHTING, binding = HALOGEN_BINDING_SHADOW_DATA, std430) readonly buffer ShadowBlock { ShadowData u_shadows[]; };

// Depth and stencil are only tested here, never written: testing them before the shader keeps
// lavapipe's early rejection despite the discards below (without it every rasterized pixel runs
// the shader).
layout(early_fragment_tests) in;
layout(push_constant) uniform LightBlock { LocalLightData u_light; };
layout(location = 0) out vec4 out_light;

// The light at the pixel's G-buffer texel (gbuffer_fetch.glsl: the pixel, or the sample being
// lit), encoded for RT0; false where the light does not shade it.
bool light_texel(ivec2 pixel, out vec4 result) {
  float depth = gbuffer_depth(pixel);
  // Volumes are depth-clamped, so a light crossing the far plane would reach sky pixels. Each
  // draw shades one depth range: the world's, or the weapon's (its volume in the weapon's projection).
  float range = u_light.params.w;
  if (is_background_depth(depth) || (range < 1.5 && gbuffer_is_weapon_depth(depth) != (range > 0.5))) return false;
  vec3 position = view_position_from_depth(gbuffer_frag_coord() * u_view.viewport.zw, depth);
  vec3 l;
  float distance;
  float attenuation = local_light_attenuation(u_light, position, l, distance);
  vec3 n = gbuffer_decode_normal(gbuffer_fetch(u_normal, pixel).xy);
  if (u_light.params.z >= 0.0 && attenuation > 0.0) {
    // k x k PCF (RendererSettings::shadow_filter_taps; 3x3 by default), each tap a hardware 2x2
    // bilinear compare; the position is pushed along the normal by a distance that grows with
    // the shadow-map texel's footprint (normal offset).
    ShadowData sd = u_shadows[int(u_light.params.z)];
    vec3 p = position + n * (sd.params.z * distance);
    int faces = int(sd.params.w);
    // Spot: the one projection. Point: the cube face the pixel lies in (its frustum holds it).
    int face = 0;
    vec3 ndc = vec3(0.0);
    for (int f = 0; f < faces; ++f) {
      vec4 clip = sd.view_to_light_clip[f] * vec4(p, 1.0);
      ndc = clip.xyz / clip.w;
      face = f;
      if (clip.w > 0.0 && abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0) break;
    }
    vec2 uv = ndc.xy * 0.5 + 0.5;
    // Taps stay inside the map, or for a cube inside the face's tile of the 3x2 grid (size / 3
    // texels each): the faces' guard band is 3 texels of a 341-texel tile (point_shadow_fov),
    // which smaller maps' PCF can reach past.
    vec2 lo = vec2(0.5 * sd.params.y), hi = vec2(1.0 - 0.5 * sd.params.y);
    if (faces > 1) {
      const float tile = floor(1.0 / (3.0 * sd.params.y)) * sd.params.y;
      const vec2 corner = vec2(face % 3, face / 3) * tile;
      uv = corner + uv * tile;
      lo = corner + 0.5 * sd.params.y;
      hi = corner + tile - 0.5 * sd.params.y;
    }
    float lit = 0.0;
    int k = int(u_view.options.x);
    float centre = 0.5 * float(k - 1);
#if defined(HALOGEN_MSAA) || defined(HALOGEN_MSAA_LOOP)
    // Per sample on an edge: the talk's alternating taps. Sample s takes the kernel's taps
    // s, s + stride, ... (stride: the sample count, or 1 for the whole kernel:
    // RendererSettings::msaa_shadow_taps_alternate, the view's options.y), so the pixel's
    // samples together take the kernel once.
    int stride = max(int(u_view.options.y), 1), taken = 0;
    for (int t = gbuffer_first_tap() % stride; t < k * k; t += stride, ++taken)
      lit += texture(u_shadow_map, vec3(clamp(uv + vec2(float(t % k) - centre, float(t / k) - centre) * sd.params.y, lo, hi),
                                        ndc.z));
    attenuation *= mix(1.0, lit / float(max(taken, 1)), sd.params.x);
#else
    for (int iy = 0; iy < k; ++iy)
      for (int ix = 0; ix < k; ++ix)
        lit += texture(u_shadow_map,
                       vec3(clamp(uv + vec2(float(ix) - centre, float(iy) - centre) * sd.params.y, lo, hi), ndc.z));
    attenuation *= mix(1.0, lit / float(k * k), sd.params.x);
#endif
  }
  vec4 ms = gbuffer_fetch(u_motion_spec, pixel);
  vec3 albedo = gbuffer_fetch(u_albedo, pixel).rgb;
  vec3 irradiance = u_light.color.rgb * attenuation;
  vec3 light = irradiance * phong(albedo, ms.w, decode_spec_power(ms.z), n, l, normalize(-position));
  result = gbuffer_encode_accumulation(light, irradiance * max(dot(n, l), 0.0));
  return true;
}

#ifdef HALOGEN_MSAA_LOOP
#include "msaa_talk.glsl"
#else
void main() {
  if (!light_texel(ivec2(gl_FragCoord.xy), out_light)) discard;
}
#endif
