// Whether a pixel of the multisampled G-buffer is an edge: one of its samples differs from
// sample 0 (RendererSettings::msaa_edge_*). Shared by the edge pass (msaa_edges.frag, which marks
// the stencil for the light passes) and the tiled compute (tiled_lights.glsl, which tests each
// pixel itself), so that both split the same pixels. A sample differs when one is background
// and the other not, one is the weapon and the other the world, their view depths differ by
// more than thresholds.x of it, their normals' cosine is below thresholds.y, or their albedo and
// sun occlusion, or specular power and intensity, differ by more than thresholds.z. Needs the
// multisampled lighting set (gbuffer_set.glsl with a multisampled gbuffer_fetch mode).
#ifndef HALOGEN_MSAA_EDGE_GLSL
#define HALOGEN_MSAA_EDGE_GLSL

bool msaa_sample_differs(ivec2 pixel, int s, float depth0, float z0, vec3 normal0, vec4 albedo0, vec2 spec0, vec2 uv,
                         vec3 thresholds) {
  float depth = texelFetch(u_depth, pixel, s).r;
  if (is_background_depth(depth) != is_background_depth(depth0) ||
      gbuffer_is_weapon_depth(depth) != gbuffer_is_weapon_depth(depth0))
    return true;
  if (is_background_depth(depth0)) return false;
  float z = view_position_from_depth(uv, depth).z;
  vec3 normal = gbuffer_decode_normal(texelFetch(u_normal, pixel, s).xy);
  vec4 albedo = texelFetch(u_albedo, pixel, s);
  vec2 spec = texelFetch(u_motion_spec, pixel, s).zw;
  return abs(z - z0) > thresholds.x * abs(z0) || dot(normal, normal0) < thresholds.y ||
         any(greaterThan(abs(albedo - albedo0), vec4(thresholds.z))) ||
         any(greaterThan(abs(spec - spec0), vec2(thresholds.z)));
}

// `uv`: the pixel centre in [0, 1] (the positions compared are rebuilt there).
bool msaa_edge(ivec2 pixel, vec2 uv, vec3 thresholds) {
  float depth0 = texelFetch(u_depth, pixel, 0).r;
  float z0 = view_position_from_depth(uv, depth0).z;
  vec3 normal0 = gbuffer_decode_normal(texelFetch(u_normal, pixel, 0).xy);
  vec4 albedo0 = texelFetch(u_albedo, pixel, 0);
  vec2 spec0 = texelFetch(u_motion_spec, pixel, 0).zw;
  int samples = textureSamples(u_depth);
  bool edge = false;
  for (int s = 1; s < samples && !edge; ++s)
    edge = msaa_sample_differs(pixel, s, depth0, z0, normal0, albedo0, spec0, uv, thresholds);
  return edge;
}
#endif
