// IEEE 754 half floats on the host: the particles' vertex colours and the half-float lightmaps.
#pragma once

#include <bit>
#include <cstdint>

#include <glm/gtc/packing.hpp>

namespace halogen::render {

// Float to half, rounded to nearest even (F. Giesen's float_to_half_fast3_rtne): beyond the
// largest half gives infinity, NaN stays NaN. glm::packHalf1x16's generic conversion cost more
// than the lighting of a particle's corner.
inline uint16_t float_to_half(float f) {
  uint32_t x = std::bit_cast<uint32_t>(f);
  const uint32_t sign = (x >> 16) & 0x8000u;
  x &= 0x7fffffffu;
  uint32_t h;
  if (x >= 0x47800000u) {  // beyond the largest half: infinity (NaN stays NaN)
    h = x > 0x7f800000u ? 0x7e00u : 0x7c00u;
  } else if (x < 0x38800000u) {  // a half subnormal or zero: let the FPU round it into place
    h = std::bit_cast<uint32_t>(std::bit_cast<float>(x) + 0.5f) - 0x3f000000u;
  } else {
    const uint32_t odd = (x >> 13) & 1u;
    x += 0xc8000fffu + odd;  // the exponent rebiased (-112 << 23), rounded to nearest even
    h = x >> 13;
  }
  return static_cast<uint16_t>(h | sign);
}

inline float half_to_float(uint16_t h) { return glm::unpackHalf1x16(h); }

}  // namespace halogen::render
