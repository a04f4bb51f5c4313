// HostImage: pixels in host memory (a readback, a decoded texture, a golden). Reading and
// writing go through OpenImageIO, so PNG, EXR and everything else OIIO knows work the same.
// Used by the renderer's readback, the glTF texture loader, the golden harness and the sandbox.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace halogen::render {

enum class PixelType : uint8_t { u8, f16, f32 };

struct HostImage {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 4;
  PixelType type = PixelType::u8;
  std::vector<std::byte> pixels;  // row-major, top row first, tightly packed

  std::size_t bytes_per_pixel() const;
  bool empty() const { return pixels.empty(); }
};

// Writes `image` to `path`; the format follows the extension (.png, .exr, ...). Creates
// missing parent folders. Alpha is straight: colour is stored as given, not divided by alpha.
// Throws render::Error naming the path and the reason.
void write_image(const HostImage& image, const std::string& path);

// Reads `path` into RGBA (`channels` forced to 4, missing alpha = 1) of the given pixel type.
// Alpha stays straight (colour not premultiplied), as the file stores it. Throws render::Error
// naming the path and the reason.
HostImage read_image(const std::string& path, PixelType type = PixelType::u8);

// Decodes an in-memory encoded image (PNG/JPEG bytes from a .glb) into RGBA8. Unlike
// read_image, colour comes premultiplied by alpha (OIIO's default, which the glTF goldens were
// made with). `name` only labels errors.
HostImage decode_image(const std::byte* data, std::size_t size, const std::string& name);

}  // namespace halogen::render
