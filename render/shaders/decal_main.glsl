// Decal pass ("primitives updating a subset of the G-buffer"): runs on the pixels the decal's
// box covers on decal-receiving surfaces (stencil), rebuilds the surface position from depth,
// projects it into the box and blends the decal's kind into the G-buffer. Never writes depth.
//   RT3 albedo      rgb' = lerp(rgb, decal albedo, a)                    (sun occlusion kept)
//   RT0 light       rgb' = lerp(rgb, intensity * (decal albedo + spec), a): the blend reads the
//                   intensity channel as DST_ALPHA (gbuffer_encoding.h, decal_fixed_accumulation)
//   RT1 normal      xy'  = lerp(xy, decal normal, a) for kinds with a normal map
//   RT2 specular    power' = lerp(power, decal power, a); intensity' = lerp(intensity, the blend
//                   constant, a), for kinds that write specular (motion vectors kept)
// a = image coverage * lifetime opacity * angle fade * fade towards the box's ends.
// Included by decal.frag and, per sample of a multisampled G-buffer, decal_ms.frag.
#include "common.glsl"
#include "gbuffer_fetch.glsl"

layout(set = HALOGEN_SET_DECAL, binding = HALOGEN_BINDING_DECAL_DEPTH) uniform gbuffer_sampler u_depth;
layout(set = HALOGEN_SET_DECAL, binding = HALOGEN_BINDING_DECAL_ALBEDO) uniform sampler2DArray u_decal_albedo;
layout(set = HALOGEN_SET_DECAL, binding = HALOGEN_BINDING_DECAL_NORMAL) uniform sampler2DArray u_decal_normal;
layout(set = HALOGEN_SET_DECAL, binding = HALOGEN_BINDING_DECALS, std430) readonly buffer DecalBlock { DecalData u_decals[]; };

// Depth and stencil are only tested, never written: test them before the shader (lavapipe
// otherwise runs it on every covered pixel, receivers or not, because of the discards).
layout(early_fragment_tests) in;
layout(location = 0) flat in uint v_decal;

layout(location = 0) out vec4 out_accumulation;  // RT0: rgb = a * pre-baked colour, a = a
layout(location = 1) out vec4 out_normal;        // RT1: xy, a = normal coverage
layout(location = 2) out vec4 out_specular;      // RT2: b = spec power, a = specular coverage
layout(location = 3) out vec4 out_albedo;        // RT3: rgb, a = coverage

// Caps a texture-coordinate derivative: across a silhouette the neighbour lies on another
// surface and would pick a blurry mip for one pixel.
vec2 capped(vec2 d) { return d * min(1.0, 0.05 / max(length(d), 1e-8)); }

void main() {
  DecalData d = u_decals[v_decal];
  // The stencil passes world surfaces only: the world's projection rebuilds the position.
  float depth = gbuffer_world_depth(gbuffer_fetch(u_depth, ivec2(gl_FragCoord.xy)).r);
  vec3 p = view_position_from_depth(u_view.inv_proj, gl_FragCoord.xy * u_view.viewport.zw, depth);
  vec3 local = (d.view_to_box * vec4(p, 1.0)).xyz;
  vec2 uv = vec2(local.x + 0.5, 0.5 - local.y);
  // Derivatives before any discard (the quad is whole): the image's footprint, and the
  // surface's geometric normal from the rebuilt positions (on a silhouette pixel it is the
  // neighbour surface's: one pixel, at most, of wrong fade). Four neighbour depth fetches
  // picking the nearer side made the whole pass 1.6x slower on lavapipe (docs/BENCHMARKS.md).
  vec2 duv_dx = capped(dFdx(uv)), duv_dy = capped(dFdy(uv));
  vec3 n = cross(dFdx(p), dFdy(p));
  if (any(greaterThan(abs(local), vec3(0.5)))) discard;
  n = normalize(n);
  if (dot(n, p) > 0.0) n = -n;  // towards the eye

  // Angle fade: no stretched decal on surfaces nearly parallel to the projection.
  float fade = smoothstep(d.fade.y, d.fade.x, dot(n, d.axis_z.xyz)) * (1.0 - smoothstep(0.4, 0.5, abs(local.z)));
  float layer = d.axis_x.w;
  vec4 albedo = textureGrad(u_decal_albedo, vec3(uv, layer), duv_dx, duv_dy);
  float a = albedo.a * d.axis_z.w * fade;
  if (a <= 0.0) discard;

  // The decal's normal map in the frame of the surface: u along the box's X, up along its Y.
  vec3 t = normalize(d.axis_x.xyz - n * dot(n, d.axis_x.xyz));
  vec3 b = cross(n, t);
  vec3 tn = textureGrad(u_decal_normal, vec3(uv, layer), duv_dx, duv_dy).xyz * 2.0 - 1.0;
  tn.xy *= d.fade.z;
  vec3 normal = normalize(t * tn.x + b * tn.y + n * max(tn.z, 1e-3));

  bool specular = d.specular.z > 0.5;
  // Kinds that keep the surface's specular assume a dielectric's 0.04 for the pre-baked term
  // (the surface's own value is in RT2, an attachment here, not readable).
  float spec_intensity = specular ? d.specular.y : 0.04;
  out_accumulation = vec4(a * decal_prebaked_colour(albedo.rgb, spec_intensity), a);
  out_normal = vec4(gbuffer_encode_normal(normal), 0.0, d.fade.z > 0.0 ? a : 0.0);
  out_specular = vec4(0.0, 0.0, d.specular.x, specular ? a : 0.0);
  out_albedo = vec4(albedo.rgb, a);
}
