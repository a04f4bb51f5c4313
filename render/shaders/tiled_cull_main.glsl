// Tiled deferred lighting, step 1 of 2 (RendererSettings::lighting = tiled): one invocation
// per 16x16 tile reduces the tile's pixels to their view-space bounding box (from the depth
// buffer: the world's and the weapon's projections both) and tests every light's sphere
// against it, writing the tile's lights as a bit mask: a dispatch per window of lights (its
// mask words). Step 2 (tiled_lights.glsl) shades.
//
// No shared memory and no barriers: a tile's work is one invocation's, which keeps the result
// free of any dependence on invocation order. A fused single-dispatch version (workgroup per
// tile, lights gathered with shared-memory atomics) measured 3x slower on lavapipe in single
// runs (docs/RENDERING.md, "Lighting methods").
#include "tiled_common.glsl"

layout(local_size_x = 64) in;

void main() {
  const uint tile = gl_GlobalInvocationID.x;
  if (tile >= u_tiled.tiles_x * u_tiled.tiles_y) return;
  const ivec2 origin = ivec2(tile % u_tiled.tiles_x, tile / u_tiled.tiles_x) * kTileSize;
  const ivec2 size = ivec2(u_view.viewport.xy);
  vec3 lo = vec3(3.0e38), hi = vec3(-3.0e38);
#ifdef HALOGEN_MSAA_LOOP
  // Multisampled: the box of every sample, each at its own position (a light reaching only an
  // edge's far samples still shades them).
  const int samples = textureSamples(u_depth);
  for (int y = origin.y; y < min(origin.y + kTileSize, size.y); ++y)
    for (int x = origin.x; x < min(origin.x + kTileSize, size.x); ++x)
      for (int s = 0; s < samples; ++s) {
        const float depth = texelFetch(u_depth, ivec2(x, y), s).r;
        if (is_background_depth(depth)) continue;
        const vec2 at = vec2(x, y) + 0.5 + gbuffer_sample_offset(samples, s);
        const vec3 p = view_position_from_depth(at * u_view.viewport.zw, depth);
        lo = min(lo, p);
        hi = max(hi, p);
      }
#else
  for (int y = origin.y; y < min(origin.y + kTileSize, size.y); ++y)
    for (int x = origin.x; x < min(origin.x + kTileSize, size.x); ++x) {
      const float depth = texelFetch(u_depth, ivec2(x, y), 0).r;
      if (is_background_depth(depth)) continue;
      const vec3 p = view_position_from_depth((vec2(x, y) + 0.5) * u_view.viewport.zw, depth);
      lo = min(lo, p);
      hi = max(hi, p);
    }
#endif
  const bool empty = lo.x > hi.x;  // sky only: no light reaches it
  const uint base = tile * u_tiled.mask_words;
  const uint first = u_tiled.first_word, last = min(first + uint(HALOGEN_LIGHT_WINDOW) / 32u, u_tiled.mask_words);
  for (uint w = first; w < last; ++w) {
    uint bits = 0u;
    for (uint b = 0; !empty && b < 32u; ++b) {
      const uint i = w * 32u + b;
      if (i >= u_tiled.light_count) break;
      const vec4 pr = u_window_lights[i - 32u * first].position_radius;
      const vec3 d = clamp(pr.xyz, lo, hi) - pr.xyz;  // the sphere against the tile's box
      if (dot(d, d) < pr.w * pr.w) bits |= 1u << b;
    }
    u_tile_masks[base + w] = bits;
  }
}
