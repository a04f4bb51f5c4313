// Tiled deferred lighting in a compute shader (RendererSettings::lighting = tiled), included by
// tiled_lights.comp (RT0 in the talk's RGBA8 sRGB, seen through a UNORM storage view) and
// tiled_lights_reference.comp (RGBA16F), which define TILED_RT0_FORMAT and
// TILED_RT0_SRGB.
//
// One workgroup per 16x16 tile: the tile's pixels rebuild their view-space positions from the
// depth buffer and reduce them to the tile's bounding box; the group tests every light's sphere
// against the box into a bit mask (order-free, so the result never depends on which invocation
// ran first); then each pixel reads the G-buffer once, shades the tile's lights in index order
// and adds the sum into RT0 the way the light passes' additive blend would. Lights come in
// chunks of kChunk, so any count works with a fixed amount of shared memory.
#include "local_light.glsl"

layout(local_size_x = 16, local_size_y = 16) in;

layout(set = 1, binding = 0) uniform sampler2D u_normal;       // RT1
layout(set = 1, binding = 1) uniform sampler2D u_motion_spec;  // RT2
layout(set = 1, binding = 2) uniform sampler2D u_albedo;       // RT3
layout(set = 1, binding = 3) uniform sampler2D u_depth;
layout(set = 1, binding = 4, TILED_RT0_FORMAT) uniform image2D u_accumulation;  // RT0

layout(push_constant) uniform TiledBlock { uint u_light_count; };

const uint kChunk = 2048;
shared uint s_min[3];  // the tile's bounding box, floats in order-preserving uint form
shared uint s_max[3];
shared uint s_mask[kChunk / 32];

// A float's bits remapped so unsigned integer order is float order (atomicMin/Max on floats).
uint ordered(float f) {
  uint u = floatBitsToUint(f);
  return (u & 0x80000000u) != 0u ? ~u : u | 0x80000000u;
}
float from_ordered(uint u) { return uintBitsToFloat((u & 0x80000000u) != 0u ? u & 0x7fffffffu : ~u); }

vec3 srgb_to_linear(vec3 c) { return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045))); }
vec3 linear_to_srgb(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
  const ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  const uint local = gl_LocalInvocationIndex;
  const uint group_size = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
  if (local < 3) {
    s_min[local] = 0xffffffffu;
    s_max[local] = 0u;
  }
  barrier();

  const bool inside = pixel.x < int(u_view.viewport.x) && pixel.y < int(u_view.viewport.y);
  const float depth = inside ? texelFetch(u_depth, pixel, 0).r : far_stored_depth();
  const bool surface = inside && !is_background_depth(depth);
  vec3 position = vec3(0.0);
  if (surface) {
    position = view_position_from_depth((vec2(pixel) + 0.5) * u_view.viewport.zw, depth);
    for (int c = 0; c < 3; ++c) {
      atomicMin(s_min[c], ordered(position[c]));
      atomicMax(s_max[c], ordered(position[c]));
    }
  }
  barrier();
  const bool tile_has_surface = s_min[0] <= s_max[0];
  const vec3 lo = vec3(from_ordered(s_min[0]), from_ordered(s_min[1]), from_ordered(s_min[2]));
  const vec3 hi = vec3(from_ordered(s_max[0]), from_ordered(s_max[1]), from_ordered(s_max[2]));

  vec3 n = vec3(0.0), albedo = vec3(0.0);
  float spec_intensity = 0.0, spec_power = 1.0;
  if (surface) {  // the G-buffer, read once for all the tile's lights
    n = gbuffer_decode_normal(texelFetch(u_normal, pixel, 0).xy);
    vec4 ms = texelFetch(u_motion_spec, pixel, 0);
    spec_intensity = ms.w;
    spec_power = decode_spec_power(ms.z);
    albedo = texelFetch(u_albedo, pixel, 0).rgb;
  }
  vec3 light = vec3(0.0);
  vec3 irradiance = vec3(0.0);
  for (uint chunk = 0; tile_has_surface && chunk < u_light_count; chunk += kChunk) {
    for (uint w = local; w < kChunk / 32; w += group_size) s_mask[w] = 0u;
    barrier();
    for (uint i = chunk + local; i < min(chunk + kChunk, u_light_count); i += group_size) {
      vec4 pr = u_local_lights[i].position_radius;
      vec3 d = clamp(pr.xyz, lo, hi) - pr.xyz;  // sphere against the tile's box
      if (dot(d, d) < pr.w * pr.w) atomicOr(s_mask[(i - chunk) / 32], 1u << ((i - chunk) % 32));
    }
    barrier();
    if (surface) {
      for (uint w = 0; w < kChunk / 32; ++w) {
        uint bits = s_mask[w];
        while (bits != 0u) {
          int b = findLSB(bits);
          bits &= bits - 1u;
          add_local_light(u_local_lights[chunk + w * 32 + uint(b)], position, n, albedo, spec_intensity, spec_power,
                          light, irradiance);
        }
      }
    }
    barrier();  // the mask is rewritten by the next chunk
  }
  if (!surface || (light == vec3(0.0) && irradiance == vec3(0.0))) return;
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
