// Tiled deferred lighting, step 2 of 2 (RendererSettings::lighting = tiled), included by
// tiled_lights.comp (RT0 in the talk's RGBA8 sRGB, seen through a UNORM storage view) and
// tiled_lights_reference.comp (RGBA16F), which define TILED_RT0_FORMAT and TILED_RT0_SRGB.
//
// One invocation per pixel: it reads the G-buffer once, shades the lights of its tile's mask
// (tiled_cull.comp) in index order, and adds the sum into RT0 the way the light passes'
// additive blend would. Multisampled (the _ms variants, HALOGEN_MSAA_LOOP), RT0 is a
// multisampled storage image and the invocation loops over the pixel's samples. A dispatch shades one window of HALOGEN_LIGHT_WINDOW lights, read from
// a uniform buffer (bindings.h says why not the storage buffer); more lights, more dispatches.
#include "tiled_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

#ifdef HALOGEN_MSAA_LOOP
#include "msaa_edge.glsl"
layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILED_ACCUMULATION, TILED_RT0_FORMAT) uniform image2DMS u_accumulation;  // RT0
#else
layout(set = HALOGEN_SET_TILED, binding = HALOGEN_BINDING_TILED_ACCUMULATION, TILED_RT0_FORMAT) uniform image2D u_accumulation;  // RT0
#endif

vec3 srgb_to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045))); }
vec3 linear_to_srgb(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

uint evaluated = 0u;  // this invocation's light evaluations (u_pixel_lights)

// The tile's lights of mask words [first, last) at the G-buffer texel gbuffer_fetch reads (the
// pixel, or the loop's sample) at depth `depth`, whose position lies at `at` (pixels), encoded
// for RT0; false where they add nothing.
bool light_texel(ivec2 pixel, uint base, uint first, uint last, vec2 at, float depth, out vec4 result) {
  if (is_background_depth(depth)) return false;
  const vec3 position = view_position_from_depth(at * u_view.viewport.zw, depth);
  const vec3 n = gbuffer_decode_normal(gbuffer_fetch(u_normal, pixel).xy);
  const vec4 ms = gbuffer_fetch(u_motion_spec, pixel);
  const vec3 albedo = gbuffer_fetch(u_albedo, pixel).rgb;
  const float spec_power = decode_spec_power(ms.z);

  vec3 light = vec3(0.0);
  vec3 irradiance = vec3(0.0);
  for (uint w = first; w < last; ++w) {
    uint bits = u_tile_masks[base + w];
    while (bits != 0u) {
      const int b = findLSB(bits);
      bits &= bits - 1u;
      add_local_light(u_window_lights[(w - first) * 32u + uint(b)], position, n, albedo, ms.w, spec_power, light, irradiance);
      ++evaluated;
    }
  }
  if (light == vec3(0.0) && irradiance == vec3(0.0)) return false;
  result = gbuffer_encode_accumulation(light, irradiance);
  return true;
}

// RT0 (multisampled: its sample s) += `added`, as the additive blend of a light pass would add it.
void add_to_rt0(ivec2 pixel, int s, vec4 added) {
#ifdef HALOGEN_MSAA_LOOP
  vec4 stored = imageLoad(u_accumulation, pixel, s);
#else
  vec4 stored = imageLoad(u_accumulation, pixel);
#endif
#if TILED_RT0_SRGB
  stored.rgb = srgb_to_linear(stored.rgb);
  vec4 sum = min(stored + added, vec4(1.0));
  sum.rgb = linear_to_srgb(sum.rgb);
#else
  vec4 sum = stored + added;
#endif
#ifdef HALOGEN_MSAA_LOOP
  imageStore(u_accumulation, pixel, s, sum);
#else
  imageStore(u_accumulation, pixel, sum);
#endif
}

void shade() {
  const ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= int(u_view.viewport.x) || pixel.y >= int(u_view.viewport.y)) return;
  // A tile no light reaches (or all sky) costs one look at its mask.
  const uvec2 tile = uvec2(pixel) / uint(kTileSize);
  const uint base = (tile.y * u_tiled.tiles_x + tile.x) * u_tiled.mask_words;
  const uint first = u_tiled.first_word, last = min(first + uint(HALOGEN_LIGHT_WINDOW) / 32u, u_tiled.mask_words);
  uint any_light = 0u;
  for (uint w = first; w < last; ++w) any_light |= u_tile_masks[base + w];
  if (any_light == 0u) return;
  const vec2 centre = vec2(pixel) + 0.5;
  vec4 added;
#ifdef HALOGEN_MSAA_LOOP
  // Multisampled (MsaaLighting in u_tiled.scheme): edges lights a pixel whose samples agree once,
  // at sample 0, and adds that to every sample, and the samples of an edge pixel (msaa_edge.glsl,
  // the edge pass's test) each on its own; the talk's lights every sample and adds their mean to
  // each; every_sample lights and adds each on its own.
  const int samples = textureSamples(u_depth);
  if (u_tiled.scheme == 0u &&
      !msaa_edge(pixel, centre * u_view.viewport.zw, vec3(u_tiled.edge_depth, u_tiled.edge_normal, u_tiled.edge_material))) {
    // Sample 0's normal and material, at the pixel centre's depth (gbuffer_fetch.glsl).
    gbuffer_sample = 0;
    if (!light_texel(pixel, base, first, last, centre, gbuffer_mean_depth(pixel), added)) return;
    for (int s = 0; s < samples; ++s) add_to_rt0(pixel, s, added);
    return;
  }
  if (u_tiled.scheme == 1u) {
    vec4 sum = vec4(0.0);
    for (int s = 0; s < samples; ++s) {
      gbuffer_sample = s;
      if (light_texel(pixel, base, first, last, centre + gbuffer_sample_offset(samples, s), gbuffer_depth(pixel), added))
        sum += added;
    }
    if (sum == vec4(0.0)) return;
    for (int s = 0; s < samples; ++s) add_to_rt0(pixel, s, sum / float(samples));
    return;
  }
  for (int s = 0; s < samples; ++s) {
    gbuffer_sample = s;
    if (light_texel(pixel, base, first, last, centre + gbuffer_sample_offset(samples, s), gbuffer_depth(pixel), added))
      add_to_rt0(pixel, s, added);
  }
#else
  if (light_texel(pixel, base, first, last, centre, gbuffer_depth(pixel), added)) add_to_rt0(pixel, 0, added);
#endif
}

void main() {
  shade();
  if (evaluated != 0u) atomicAdd(u_pixel_lights, evaluated);
}
