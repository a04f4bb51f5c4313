// Tiled deferred lighting, step 2 of 2 (RendererSettings::lighting = tiled), included by
// tiled_lights.comp (RT0 in the talk's RGBA8 sRGB, seen through a UNORM storage view) and
// tiled_lights_reference.comp (RGBA16F), which define TILED_RT0_FORMAT and TILED_RT0_SRGB.
//
// One invocation per pixel: it reads the G-buffer once, shades the lights of its tile's mask
// (tiled_cull.comp) in index order, and adds the sum into RT0 the way the light passes'
// additive blend would. A dispatch shades one window of HALOGEN_LIGHT_WINDOW lights, read from
// a uniform buffer (bindings.h says why not the storage buffer); more lights, more dispatches.
#include "tiled_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILED_ACCUMULATION, TILED_RT0_FORMAT) uniform image2D u_accumulation;  // RT0

vec3 srgb_to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045))); }
vec3 linear_to_srgb(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
  const ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= int(u_view.viewport.x) || pixel.y >= int(u_view.viewport.y)) return;
  // A tile no light reaches (or all sky) costs one look at its mask.
  const uvec2 tile = uvec2(pixel) / uint(kTileSize);
  const uint base = (tile.y * u_tiled.tiles_x + tile.x) * u_tiled.mask_words;
  const uint first = u_tiled.first_word, last = min(first + uint(HALOGEN_LIGHT_WINDOW) / 32u, u_tiled.mask_words);
  uint any_light = 0u;
  for (uint w = first; w < last; ++w) any_light |= u_tile_masks[base + w];
  if (any_light == 0u) return;
  const float depth = texelFetch(u_depth, pixel, 0).r;
  if (is_background_depth(depth)) return;
  const vec3 position = view_position_from_depth((vec2(pixel) + 0.5) * u_view.viewport.zw, depth);
  const vec3 n = gbuffer_decode_normal(texelFetch(u_normal, pixel, 0).xy);
  const vec4 ms = texelFetch(u_motion_spec, pixel, 0);
  const vec3 albedo = texelFetch(u_albedo, pixel, 0).rgb;
  const float spec_power = decode_spec_power(ms.z);

  vec3 light = vec3(0.0);
  vec3 irradiance = vec3(0.0);
  for (uint w = first; w < last; ++w) {
    uint bits = u_tile_masks[base + w];
    while (bits != 0u) {
      const int b = findLSB(bits);
      bits &= bits - 1u;
      add_local_light(u_window_lights[(w - first) * 32u + uint(b)], position, n, albedo, ms.w, spec_power, light, irradiance);
    }
  }
  if (light == vec3(0.0) && irradiance == vec3(0.0)) return;
  // RT0 += the sum, as the additive blend of a light pass would add it.
  vec4 stored = imageLoad(u_accumulation, pixel);
#if TILED_RT0_SRGB
  stored.rgb = srgb_to_linear(stored.rgb);
  vec4 sum = min(stored + gbuffer_encode_accumulation(light, irradiance), vec4(1.0));
  sum.rgb = linear_to_srgb(sum.rgb);
#else
  vec4 sum = stored + gbuffer_encode_accumulation(light, irradiance);
#endif
  imageStore(u_accumulation, pixel, sum);
}
