// The one definition of every G-buffer encoding, compiled both as GLSL (render/shaders include
// it) and as C++ (namespace halogen::encoding, on GLM), so tests check the exact arithmetic the
// shaders run. Keep to the common subset: float/vecN/matN, no references, no overloading,
// literals with an f suffix.
//
// Layout (the talk's "G-Buffer: our approach"; about 18.4 MB at 1280x720):
//   RT0 R8G8B8A8_SRGB     lighting accumulation RGB / 2 (range [0..2]), A = intensity / 2: the
//                         luminance of the light reaching the surface, before albedo (decals
//                         fix the accumulation with it, docs/RENDERING.md "Decals")
//   RT1 R16G16_SFLOAT     view-space normal, octahedral (encode_normal_octahedral). The
//                         talk's X, Y with Z rebuilt (encode_normal, kept for comparison)
//                         mirrors normals facing away from the view axis: docs/STABILITY.md
//   RT2 R8G8B8A8_UNORM    screen-space motion XY (encode_motion), spec power, spec intensity
//   RT3 R8G8B8A8_SRGB     diffuse albedo RGB, sun occlusion
//   D24_UNORM_S8_UINT     depth (position rebuilt from it), stencil (decal receivers, then
//                         light marking). The weapon view-model owns stored depths
//                         [0, kWeaponDepthEnd), the world [kWeaponDepthEnd, 1].
// The reference precision (RendererDesc::precision, docs/RENDERING.md "Reference mode") keeps
// the layout but not the packing: RT0 R16G16B16A16_SFLOAT with light and intensity unscaled
// (no [0..2] clamp), RT1 R32G32_SFLOAT (octahedral, as in the default), and
// D32_SFLOAT_S8_UINT with reversed Z (near 1, far 0): the world in stored [0, 1 -
// kWeaponDepthEnd], the weapon in (1 - kWeaponDepthEnd, 1]. The *_reference functions below.
#ifndef HALOGEN_GBUFFER_ENCODING_H
#define HALOGEN_GBUFFER_ENCODING_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halogen::encoding {
using namespace glm;
#define HG_FN inline
#define HG_CONST constexpr
#else
#define HG_FN
#define HG_CONST const
#endif

// Accumulation and intensity are stored halved so that [0..2] fits UNORM's [0..1].
HG_CONST float kAccumulationRange = 2.0f;

// Specular power stored as log2(power) / 10.5: "high range and still high precision for low
// shininess". Representable powers are [1, 2^10.5 = 1448.15]; larger ones clamp.
HG_CONST float kSpecPowerLog2Scale = 10.5f;
HG_CONST float kMaxSpecPower = 1448.1547f;

// Motion vectors: screen-space delta in UV units (current - previous), scaled so +-1/16 of the
// screen per frame fits UNORM8; 1 step = 1/(255*8) of the screen (0.63 px at 1280 wide).
HG_CONST float kMotionScale = 8.0f;

HG_FN float luminance(vec3 c) { return dot(c, vec3(0.2126f, 0.7152f, 0.0722f)); }

HG_FN float encode_spec_power(float power) {
  return clamp(log2(max(power, 1.0f)) / kSpecPowerLog2Scale, 0.0f, 1.0f);
}
HG_FN float decode_spec_power(float encoded) { return exp2(encoded * kSpecPowerLog2Scale); }

// The talk's view-space normal: store X and Y; Z = +sqrt(1 - x^2 - y^2) (surfaces facing the
// camera). Not what the G-buffer stores any more (see RT1 above); kept as the measured baseline.
HG_FN vec2 encode_normal(vec3 n) { return vec2(n.x, n.y); }
HG_FN vec3 decode_normal(vec2 e) { return vec3(e.x, e.y, sqrt(max(1.0f - dot(e, e), 0.0f))); }

// The depth-range split ("rendered into first 5% of depth buffer range"): the weapon pass's
// viewport maps its projection's depth 0..1 to stored [0, kWeaponDepthEnd], the world's to
// [kWeaponDepthEnd, 1]. These map a stored depth back to the depth of its projection.
HG_CONST float kWeaponDepthEnd = 0.05f;
HG_FN bool is_weapon_depth(float stored) { return stored < kWeaponDepthEnd; }
HG_FN float world_depth_from_stored(float stored) {
  return max((stored - kWeaponDepthEnd) / (1.0f - kWeaponDepthEnd), 0.0f);
}
HG_FN float weapon_depth_from_stored(float stored) { return stored / kWeaponDepthEnd; }

// Position rebuilt from depth: `uv` in [0, 1] with the top-left origin, `depth` the
// projection's own depth (Vulkan 0..1, see world_depth_from_stored), through the inverse
// projection. The talk's "position computed from depth buffer and pixel coordinates".
HG_FN vec3 view_position_from_depth(mat4 inv_proj, vec2 uv, float depth) {
  vec4 clip = vec4(uv.x * 2.0f - 1.0f, uv.y * 2.0f - 1.0f, depth, 1.0f);
  vec4 view = inv_proj * clip;
  return vec3(view.x, view.y, view.z) / view.w;
}

// --- the reference precision ---
// Octahedral normal: the unit sphere folded onto the square [-1, 1]^2 (lower hemisphere into
// the corners), so every direction, z < 0 included, survives.
HG_FN vec2 encode_normal_octahedral(vec3 n) {
  vec3 m = n / max(abs(n.x) + abs(n.y) + abs(n.z), 1e-20f);
  if (m.z >= 0.0f) return vec2(m.x, m.y);
  return vec2((1.0f - abs(m.y)) * (m.x >= 0.0f ? 1.0f : -1.0f), (1.0f - abs(m.x)) * (m.y >= 0.0f ? 1.0f : -1.0f));
}
HG_FN vec3 decode_normal_octahedral(vec2 e) {
  vec3 n = vec3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
  float t = max(-n.z, 0.0f);
  n.x += n.x >= 0.0f ? -t : t;
  n.y += n.y >= 0.0f ? -t : t;
  return normalize(n);
}
// The reference's RGBA16F keeps light far beyond the talk's range, but each write at most
// kMaxReferenceLight: 65 of them on one pixel still sum to a finite half (65504), where a
// 1e6-intensity light would otherwise store infinity (docs/STABILITY.md, "Light extremes").
HG_CONST float kMaxReferenceLight = 1000.0f;
HG_FN vec4 encode_accumulation_reference(vec3 light, vec3 irradiance) {
  return vec4(clamp(light, vec3(0.0f), vec3(kMaxReferenceLight)), clamp(luminance(irradiance), 0.0f, kMaxReferenceLight));
}
HG_FN bool is_weapon_depth_reference(float stored) { return stored > 1.0f - kWeaponDepthEnd; }
HG_FN float world_depth_from_stored_reference(float stored) { return min(stored / (1.0f - kWeaponDepthEnd), 1.0f); }
HG_FN float weapon_depth_from_stored_reference(float stored) {
  return (stored - (1.0f - kWeaponDepthEnd)) / kWeaponDepthEnd;
}

HG_FN vec2 encode_motion(vec2 delta_uv) { return clamp(delta_uv * kMotionScale + 0.5f, 0.0f, 1.0f); }
HG_FN vec2 decode_motion(vec2 e) { return (e - 0.5f) / kMotionScale; }

// RT0: accumulated light (linear, [0..2]) and the irradiance behind it (the light reaching
// the surface, before albedo) -> stored RGBA (before the sRGB encode of the format's RGB).
HG_FN vec4 encode_accumulation(vec3 light, vec3 irradiance) {
  vec3 c = clamp(light, 0.0f, kAccumulationRange);
  return vec4(c / kAccumulationRange, clamp(luminance(irradiance), 0.0f, kAccumulationRange) / kAccumulationRange);
}
HG_FN float decode_intensity(float stored) { return stored * kAccumulationRange; }
HG_FN vec3 decode_accumulation(vec4 stored) { return vec3(stored.x, stored.y, stored.z) * kAccumulationRange; }

// glTF metallic-roughness -> the G-buffer's Phong terms (documented in docs/RENDERING.md):
//   diffuse albedo     = base colour * (1 - metallic)
//   specular intensity = mix(0.04, max component of base colour, metallic)
//   specular power     = 2 / alpha^2 - 2 with alpha = roughness^2 (the Blinn-Phong exponent
//                        whose lobe matches GGX's width), clamped to [1, kMaxSpecPower]
HG_FN vec3 material_albedo(vec3 base_color, float metallic) { return base_color * (1.0f - metallic); }
HG_FN float material_spec_intensity(vec3 base_color, float metallic) {
  return mix(0.04f, max(base_color.x, max(base_color.y, base_color.z)), metallic);
}
HG_FN float material_spec_power(float roughness) {
  float alpha = max(roughness * roughness, 0.001f);
  return clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, kMaxSpecPower);
}

// Decals ("use G-Buffer intensity channel to fix accumulation"): where a decal of coverage a
// lands, the pre-baked light already in RT0 was intensity * (surface albedo + specular) (+
// emissive). The decal pass blends RT0 towards intensity * (decal albedo + specular) with the
// fixed-function blend  rgb' = src * DST_ALPHA + rgb * (1 - SRC_ALPHA),  src = a * colour:
// stored rgb = light / 2 and stored alpha = intensity / 2, so this is, unhalved,
//   light' = (1 - a) * light + a * intensity * colour.
// Exact for grey pre-baked light; a coloured ambient keeps only its luminance under decals.
HG_FN vec3 decal_prebaked_colour(vec3 decal_albedo, float spec_intensity) {
  return decal_albedo + vec3(spec_intensity);
}
HG_FN vec3 decal_fixed_accumulation(vec3 light, float intensity, vec3 decal_albedo, float spec_intensity, float a) {
  return (1.0f - a) * light + a * intensity * decal_prebaked_colour(decal_albedo, spec_intensity);
}

// Phong with energy normalisation (p + 2) / 8, as every light shader evaluates it.
// n, l, v: unit vectors in view space (l towards the light, v towards the eye).
HG_FN vec3 phong(vec3 albedo, float spec_intensity, float spec_power, vec3 n, vec3 l, vec3 v) {
  float n_dot_l = max(dot(n, l), 0.0f);
  vec3 r = 2.0f * dot(n, l) * n - l;
  float spec = spec_intensity * (spec_power + 2.0f) * 0.125f * pow(max(dot(r, v), 0.0f), spec_power);
  return (albedo + vec3(spec)) * n_dot_l;
}

// Local light distance attenuation: (1 - (d/r)^2)^2, exactly 0 at and beyond the radius.
HG_FN float light_attenuation(float distance, float radius) {
  float x = clamp(1.0f - (distance * distance) / (radius * radius), 0.0f, 1.0f);
  return x * x;
}

// Spot cone falloff between the outer and inner half-angles (given as cosines).
HG_FN float spot_falloff(float cos_angle, float cos_outer, float cos_inner) {
  return smoothstep(cos_outer, max(cos_inner, cos_outer + 1e-4f), cos_angle);
}

#ifdef __cplusplus
}  // namespace halogen::encoding
#endif
#undef HG_FN
#undef HG_CONST
#endif
