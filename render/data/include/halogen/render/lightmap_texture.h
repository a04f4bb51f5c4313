// The forms a level's lightmaps take on the device (issue 21; docs/RENDERING.md "Lightmaps"):
//   yuv_bc3     the talk's: "YUV color space, S3TC5 with Y in alpha, sun occlusion in B channel,
//               dynamic range [0..2]". Per texel Y (luma, YCoCg's) / 2 in alpha, which BC3's
//               alpha block keeps at 8 levels between two 8-bit end points per 4x4 block; the
//               chroma as ratios to Y (Co / Y in [-2, 2], Cg / Y in [-1, 1]) in R and G, so a
//               dark texel keeps its hue; the sun occlusion in B. 1 byte per texel.
//   half_float  RGBA16F: light RGB, sun occlusion A, as baked (8 bytes per texel).
// Plain data, no Vulkan: the encoder (libsquish for BC3, its best cluster fit), and the decoder
// the shader's arithmetic mirrors, so tests and benchmarks measure the error a form costs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/lightmap_set.h"

namespace halogen::render {

enum class LightmapFormat : uint8_t { yuv_bc3, half_float };
std::string_view lightmap_format_name(LightmapFormat f);

// Every page of `set` in `format`, pages one after the other (BC3: 16 bytes per 4x4 block, row
// of blocks after row; half: 8 bytes per texel, row-major). Pages must be a multiple of 4 on a
// side for BC3 (the baker's are powers of two).
struct LightmapTexels {
  LightmapFormat format = LightmapFormat::half_float;
  uint32_t size = 0;   // texels on a page's side
  uint32_t pages = 0;
  std::vector<std::byte> bytes;
};
LightmapTexels encode_lightmaps(const LightmapSet& set, LightmapFormat format);

// One texel's (light RGB, sun occlusion) as the geometry pass reads it back from `texels`
// (nearest: the texel itself).
glm::vec4 decode_lightmap_texel(const LightmapTexels& texels, uint32_t page, uint32_t x, uint32_t y);

// The YUV split of the compressed form and its inverse (what gbuffer_lightmap.frag computes
// from the filtered texel): light in [0, 2] and occlusion -> RGBA in [0, 1].
glm::vec4 lightmap_to_yuv(const glm::vec3& light, float sun_occlusion);
glm::vec3 lightmap_from_yuv(const glm::vec4& yuv);

}  // namespace halogen::render
