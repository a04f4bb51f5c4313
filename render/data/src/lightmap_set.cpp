// See lightmap_set.h.
#include "halogen/render/lightmap_set.h"

#include <algorithm>
#include <cmath>

namespace halogen::render {

glm::vec4 LightmapSet::sample(uint32_t page, glm::vec2 uv) const {
  if (page >= pages.size() || pages[page].type != PixelType::f32 || pages[page].width == 0 || pages[page].height == 0)
    return {0.0f, 0.0f, 0.0f, 1.0f};
  const HostImage& img = pages[page];
  const auto* px = reinterpret_cast<const float*>(img.pixels.data());
  auto texel = [&](int x, int y) {
    x = std::clamp(x, 0, int(img.width) - 1);
    y = std::clamp(y, 0, int(img.height) - 1);
    const float* p = px + (std::size_t(y) * img.width + std::size_t(x)) * 4;
    return glm::vec4(p[0], p[1], p[2], p[3]);
  };
  const float fx = uv.x * float(img.width) - 0.5f, fy = uv.y * float(img.height) - 0.5f;
  if (!std::isfinite(fx) || !std::isfinite(fy)) return texel(0, 0);
  const float x0 = std::floor(fx), y0 = std::floor(fy);
  const float ax = fx - x0, ay = fy - y0;
  const int ix = int(std::clamp(x0, -1.0f, float(img.width))), iy = int(std::clamp(y0, -1.0f, float(img.height)));
  return glm::mix(glm::mix(texel(ix, iy), texel(ix + 1, iy), ax), glm::mix(texel(ix, iy + 1), texel(ix + 1, iy + 1), ax), ay);
}

std::size_t LightmapSet::bytes() const {
  std::size_t n = 0;
  for (const HostImage& p : pages) n += p.pixels.size();
  return n;
}

}  // namespace halogen::render
