// See lightmap_texture.h.
#include "halogen/render/lightmap_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <squish.h>

#include "halogen/render/half.h"

namespace halogen::render {
namespace {

uint8_t unorm8(float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

std::string_view lightmap_format_name(LightmapFormat f) { return f == LightmapFormat::yuv_bc3 ? "yuv_bc3" : "half_float"; }

glm::vec4 lightmap_to_yuv(const glm::vec3& light, float sun_occlusion) {
  const glm::vec3 c = glm::clamp(light, glm::vec3(0.0f), glm::vec3(2.0f));
  const float y = 0.25f * c.r + 0.5f * c.g + 0.25f * c.b;
  const float co = 0.5f * (c.r - c.b), cg = 0.5f * c.g - 0.25f * (c.r + c.b);
  const float u = y > 1e-5f ? co / y : 0.0f, v = y > 1e-5f ? cg / y : 0.0f;  // [-2, 2] and [-1, 1]
  return {u * 0.25f + 0.5f, v * 0.5f + 0.5f, std::clamp(sun_occlusion, 0.0f, 1.0f), y * 0.5f};
}

glm::vec3 lightmap_from_yuv(const glm::vec4& e) {
  const float y = e.a * 2.0f, co = y * (e.r * 4.0f - 2.0f), cg = y * (e.g * 2.0f - 1.0f);
  return glm::max(glm::vec3(y + co - cg, y + cg, y - co - cg), glm::vec3(0.0f));
}

LightmapTexels encode_lightmaps(const LightmapSet& set, LightmapFormat format) {
  LightmapTexels out;
  out.format = format;
  out.size = set.page_size;
  out.pages = static_cast<uint32_t>(set.pages.size());
  const std::size_t n = std::size_t(out.size) * out.size;
  for (const HostImage& page : set.pages)
    if (page.type != PixelType::f32 || page.width != out.size || page.height != out.size)
      throw std::invalid_argument("encode_lightmaps: a page that is not " + std::to_string(out.size) + " square RGBA32F");
  if (format == LightmapFormat::half_float) {
    out.bytes.resize(n * 8 * out.pages);
    auto* dst = reinterpret_cast<uint16_t*>(out.bytes.data());
    for (const HostImage& page : set.pages) {
      const auto* src = reinterpret_cast<const float*>(page.pixels.data());
      for (std::size_t i = 0; i < n * 4; ++i) *dst++ = float_to_half(std::clamp(src[i], -65504.0f, 65504.0f));  // the largest finite half
    }
    return out;
  }
  if (out.size % 4 != 0) throw std::invalid_argument("encode_lightmaps: BC3 pages must be a multiple of 4 texels on a side");
  const int flags = squish::kDxt5 | squish::kColourClusterFit;  // uniform channel weights (no metric)
  const std::size_t page_bytes = std::size_t(squish::GetStorageRequirements(int(out.size), int(out.size), flags));
  out.bytes.resize(page_bytes * out.pages);
  std::vector<uint8_t> rgba(n * 4);
  for (uint32_t p = 0; p < out.pages; ++p) {
    const auto* src = reinterpret_cast<const float*>(set.pages[p].pixels.data());
    for (std::size_t i = 0; i < n; ++i) {
      const glm::vec4 e = lightmap_to_yuv({src[4 * i], src[4 * i + 1], src[4 * i + 2]}, src[4 * i + 3]);
      for (int c = 0; c < 4; ++c) rgba[4 * i + c] = unorm8(e[c]);
    }
    squish::CompressImage(rgba.data(), int(out.size), int(out.size), out.bytes.data() + p * page_bytes, flags);
  }
  return out;
}

glm::vec4 decode_lightmap_texel(const LightmapTexels& t, uint32_t page, uint32_t x, uint32_t y) {
  if (page >= t.pages || x >= t.size || y >= t.size) return {0.0f, 0.0f, 0.0f, 1.0f};
  if (t.format == LightmapFormat::half_float) {
    const auto* h = reinterpret_cast<const uint16_t*>(t.bytes.data()) + ((std::size_t(page) * t.size + y) * t.size + x) * 4;
    return {half_to_float(h[0]), half_to_float(h[1]), half_to_float(h[2]), half_to_float(h[3])};
  }
  const std::size_t blocks = t.size / 4;
  const std::byte* block = t.bytes.data() + std::size_t(page) * blocks * blocks * 16 + ((y / 4) * blocks + x / 4) * 16;
  uint8_t rgba[16 * 4];
  squish::Decompress(rgba, block, squish::kDxt5);
  const uint8_t* px = rgba + ((y % 4) * 4 + x % 4) * 4;
  const glm::vec4 e(px[0] / 255.0f, px[1] / 255.0f, px[2] / 255.0f, px[3] / 255.0f);
  return glm::vec4(lightmap_from_yuv(e), e.b);
}

}  // namespace halogen::render
