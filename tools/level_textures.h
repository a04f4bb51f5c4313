// The sandbox level's tiling materials (concrete, painted block walls, steel plate, wooden
// planks), made in memory from the parameters in assets/textures/level_textures.json.
// tools/make_level_textures.cpp writes them as PNGs next to that file; tests/render/
// level_textures_test.cpp checks that the committed PNGs are exactly what this code makes from
// the committed parameters, and that every texture tiles without a seam.
//
// Each material is three RGBA8 images of `size` x `size` texels covering one tile:
//   NAME_albedo.png  sRGB base colour, alpha 255
//   NAME_normal.png  tangent-space normal (decal_textures.h's convention: +Y up the image)
//   NAME_orm.png     glTF's packing: R ambient occlusion, G roughness, B metallic
// Every feature (noise lattice, block, panel, plank) divides the tile a whole number of times,
// so the right edge continues into the left and the bottom into the top.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "halogen/render/host_image.h"

namespace halogen::tools {

enum class TexturePattern { concrete, blocks, plate, planks };

struct LevelMaterialParams {
  std::string name;  // file stem: NAME_albedo.png, ...
  TexturePattern pattern = TexturePattern::concrete;
  uint32_t seed = 1;
  std::array<float, 3> colour{0.5f, 0.5f, 0.5f};  // linear mean base colour of the main surface
  std::array<float, 3> under{0.3f, 0.3f, 0.3f};   // blocks: the concrete under chipped paint
  float variation = 0.2f;  // relative albedo variation of the large blotches
  float relief = 1.5f;     // height of the relief, in texels (the normal map's strength)
  std::array<float, 2> roughness{0.6f, 0.9f};  // range, spread by the fine noise
  float metallic = 0.0f;
  uint32_t rows = 4;     // concrete: formwork board rows; blocks: block courses; planks: planks
  uint32_t columns = 2;  // blocks: blocks per course; plate: panels per side
  float wear = 0.2f;     // blocks: share of chipped paint; plate: share of worn, shinier patches
  float pores = 0.3f;    // concrete: share of pore cells holding a pore
};

struct LevelTextureParams {
  uint32_t size = 256;
  std::vector<LevelMaterialParams> materials;
};

// Reads the parameter file (docs/LEVELS.md, "Materials"); a bad file throws render::Error naming
// the file and the field.
LevelTextureParams read_level_texture_params(const std::string& path);

// One texel of a material before it is written: linear albedo, height in texels, roughness,
// metalness, at (u, v) in tiles of a `texels`-wide texture. Periodic: (u + 1, v) and (u, v + 1)
// give the same texel, which is what makes the images tile.
struct LevelTexel {
  std::array<float, 3> albedo;
  float height, roughness, metallic;
};
LevelTexel sample_level_material(const LevelMaterialParams& material, float u, float v, uint32_t texels);

struct LevelTexture {
  std::string file;  // e.g. "concrete_albedo.png"
  render::HostImage image;
};

// Per material, in the parameters' order: albedo, normal, orm.
std::vector<LevelTexture> make_level_textures(const LevelTextureParams& params);

}  // namespace halogen::tools
