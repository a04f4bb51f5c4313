// The procedural decal textures of assets/decals/ (bullet hole, poster, crack, stain), made in
// memory. tools/make_decal_textures.cpp writes them as PNGs; tests/render/decal_set_test.cpp
// checks that the committed PNGs are exactly what this code makes.
//
// Deterministic: fixed-seed integer hash noise, no global random state, no threads. Albedo
// images are RGBA8, sRGB colour, alpha = coverage (antialiased edges; RGB keeps the decal's
// colour where alpha is 0, so filtering does not darken the edges). Normal maps are RGBA8,
// tangent space * 0.5 + 0.5, +X towards increasing column (u), +Y towards row 0 (up in the
// image, glTF's "green up"), +Z out of the surface; computed from a height field with central
// differences, exactly (128, 128, 255) where the height is flat.
#pragma once

#include <string>
#include <vector>

#include "halogen/render/host_image.h"

namespace halogen::tools {

inline constexpr uint32_t kDecalTextureSize = 256;

struct DecalTexture {
  std::string file;  // e.g. "bullet_hole_albedo.png"
  render::HostImage image;
};

// In this order: bullet_hole_albedo, bullet_hole_normal, poster_albedo, crack_albedo,
// crack_normal, stain_albedo.
std::vector<DecalTexture> make_decal_textures();

}  // namespace halogen::tools
