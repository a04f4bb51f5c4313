// Command-line pieces the render benchmarks share.
#pragma once

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace halogen::bench {

// "1280x720,640x360" -> the sizes, each side in [16, 8192]; `require_16_9`: every size must be
// 16:9 (the scenes' frames are). Throws std::runtime_error naming a bad item.
inline std::vector<std::pair<uint32_t, uint32_t>> parse_sizes(const std::string& text, bool require_16_9) {
  std::vector<std::pair<uint32_t, uint32_t>> sizes;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    uint32_t w = 0, h = 0;
    if (std::sscanf(item.c_str(), "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
      throw std::runtime_error("bad size '" + item + "'");
    if (require_16_9 && w * 9 != h * 16) throw std::runtime_error("size '" + item + "' is not 16:9, the scenes' frames are");
    sizes.emplace_back(w, h);
  }
  if (sizes.empty()) throw std::runtime_error("no size given");
  return sizes;
}

}  // namespace halogen::bench
