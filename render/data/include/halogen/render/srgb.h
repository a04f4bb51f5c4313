// The sRGB transfer curve (IEC 61966-2-1) for 8-bit codes: the IBL maps' encoding, the ground
// truth's PNGs, the procedural textures of tools/.
#pragma once

#include <cstdint>

namespace halogen::render {

// Linear light in [0, 1] (clamped; NaN as 0) -> the nearest 8-bit sRGB code, without a pow per
// call (a table: an IBL map encodes 192 of these per object per frame).
uint8_t linear_to_srgb8(float linear);

// An 8-bit sRGB code -> linear light in [0, 1].
float srgb8_to_linear(uint8_t code);

}  // namespace halogen::render
