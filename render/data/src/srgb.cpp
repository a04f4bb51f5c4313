// See srgb.h.
#include "halogen/render/srgb.h"

#include <algorithm>
#include <cmath>

namespace halogen::render {

namespace {

// Linear [0, 1] -> 8-bit sRGB rounded to nearest without a pow per channel (the map's encoding
// is 192 of these per object): the code at the start of the value's cell of a 8192-cell grid,
// then one step up if the value passes the next code's threshold (the linear value half-way
// between two codes). Cells are narrower than the closest two thresholds (3e-4 apart, at
// black), so one step is all a cell can hold: the same code as rounding the sRGB curve.
struct SrgbTable {
  static constexpr int kCells = 8192;
  float threshold[256];  // [c]: where code c + 1 begins; [255] above every input
  uint8_t start[kCells + 1];
  SrgbTable() {
    for (int c = 0; c < 255; ++c) {
      const double s = (c + 0.5) / 255.0;
      threshold[c] = float(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
    }
    threshold[255] = 2.0f;
    int code = 0;
    for (int i = 0; i <= kCells; ++i) {
      const float v = float(i) / float(kCells);
      while (code < 255 && v >= threshold[code]) ++code;
      start[i] = static_cast<uint8_t>(code);
    }
  }
};
}  // namespace

uint8_t linear_to_srgb8(float c) {
  static const SrgbTable table;
  c = std::isnan(c) ? 0.0f : std::clamp(c, 0.0f, 1.0f);
  const uint8_t code = table.start[int(c * float(SrgbTable::kCells))];
  return static_cast<uint8_t>(code + (c >= table.threshold[code] ? 1 : 0));
}


float srgb8_to_linear(uint8_t v) {
  const float c = float(v) / 255.0f;
  return c > 0.04045f ? std::pow((c + 0.055f) / 1.055f, 2.4f) : c / 12.92f;
}

}  // namespace halogen::render
