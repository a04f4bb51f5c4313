// A SceneAsset material evaluated at a ray hit on the CPU, exactly as render/shaders/
// material.glsl evaluates it at a fragment: the same texture roles, the same glTF
// metallic-roughness conversion (the shared encoding header's material_* functions), the same
// normal-map and degenerate-normal rules. Differences (documented in docs/BAKING.md): textures
// are sampled bilinearly from their full-resolution level (no mip chain), and nothing is
// quantised into the G-buffer's 8-bit channels. Used by the tracer's filters (alpha mask) and
// by the ground-truth shading.
#pragma once

#include <glm/glm.hpp>

#include "halogen/render/scene_asset.h"

namespace halogen::bake {

// Bilinear, repeat-wrapped, from level 0; sRGB textures decoded per texel before filtering (what
// a VK_FORMAT_R8G8B8A8_SRGB sampler does). A missing texture (kNoTexture or out of range, or an
// empty image) reads `fallback`.
glm::vec4 sample_texture(const render::SceneAsset& asset, int32_t texture, glm::vec2 uv, glm::vec4 fallback);

// What the vertex stage hands the material: world-space interpolated (not normalised) normal
// and tangent (w: bitangent sign), the texture coordinate, whether the face is the front one,
// and the unit vector towards the eye (the normal a collapsed normal falls back to).
struct SurfaceInputs {
  glm::vec3 normal{0.0f, 1.0f, 0.0f};
  glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};
  glm::vec2 uv{0.0f};
  bool front_facing = true;
  glm::vec3 to_eye{0.0f, 0.0f, 1.0f};
};

// material.glsl's Surface, world space.
struct Surface {
  glm::vec3 normal{0.0f, 1.0f, 0.0f};  // unit, flipped on back faces
  glm::vec3 albedo{0.0f};               // diffuse
  float spec_intensity = 0.0f;
  float spec_power = 1.0f;
  float occlusion = 1.0f;
  glm::vec3 emissive{0.0f};
  float sun_occlusion = 1.0f;  // the material's pre-baked sun visibility (G-buffer RT3.a)
};

Surface evaluate_surface(const render::SceneAsset& asset, const render::MaterialAsset& material, const SurfaceInputs& in);

// True where an alpha-masked material cuts the surface away at `uv` (base colour alpha below
// the cutoff); always false for opaque materials.
bool alpha_cut(const render::SceneAsset& asset, const render::MaterialAsset& material, glm::vec2 uv);

}  // namespace halogen::bake
