// See host_image.h. OpenImageIO does the codecs; this file only maps between HostImage and
// OIIO's ImageSpec/TypeDesc and turns OIIO's error strings into render::Error.
#include "halogen/render/host_image.h"

#include <cstring>
#include <filesystem>
#include <memory>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "halogen/render/error.h"

namespace halogen::render {
namespace {

OIIO::TypeDesc oiio_type(PixelType t) {
  switch (t) {
    case PixelType::u8: return OIIO::TypeDesc::UINT8;
    case PixelType::f16: return OIIO::TypeDesc::HALF;
    case PixelType::f32: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UINT8;
}

std::size_t type_size(PixelType t) { return t == PixelType::u8 ? 1 : t == PixelType::f16 ? 2 : 4; }

// Reads all of `in` as RGBA of `type`: grey becomes grey-grey-grey, missing alpha becomes 1.
HostImage read_rgba(OIIO::ImageInput& in, PixelType type, const std::string& name) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw Error("image '" + name + "' has no pixels");
  HostImage image;
  image.width = static_cast<uint32_t>(spec.width);
  image.height = static_cast<uint32_t>(spec.height);
  image.channels = 4;
  image.type = type;
  const std::size_t ts = type_size(type);
  const int nc = spec.nchannels;
  std::vector<std::byte> src(std::size_t(spec.width) * spec.height * nc * ts);
  if (!in.read_image(0, 0, 0, nc, oiio_type(type), src.data()))
    throw Error("image '" + name + "' could not be decoded: " + in.geterror());
  image.pixels.resize(std::size_t(image.width) * image.height * 4 * ts);
  const std::size_t n = std::size_t(image.width) * image.height;
  // One opaque alpha value in the destination type.
  std::byte one[4]{};
  if (type == PixelType::u8) {
    one[0] = std::byte{255};
  } else if (type == PixelType::f16) {
    const uint16_t h = 0x3C00;
    std::memcpy(one, &h, 2);
  } else {
    const float f = 1.0f;
    std::memcpy(one, &f, 4);
  }
  for (std::size_t p = 0; p < n; ++p) {
    const std::byte* s = src.data() + p * nc * ts;
    std::byte* d = image.pixels.data() + p * 4 * ts;
    for (int c = 0; c < 4; ++c) {
      const std::byte* from = nc >= 3 ? (c < nc ? s + c * ts : one) : (c < 3 ? s : (nc == 2 ? s + ts : one));
      std::memcpy(d + c * ts, from, ts);
    }
  }
  return image;
}

}  // namespace

std::size_t HostImage::bytes_per_pixel() const { return channels * type_size(type); }

void write_image(const HostImage& image, const std::string& path) {
  if (image.empty() || image.pixels.size() < std::size_t(image.width) * image.height * image.bytes_per_pixel())
    throw Error("cannot write '" + path + "': the image holds no (or too few) pixels");
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("cannot create folder '" + parent.string() + "': " + ec.message());

  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) throw Error("cannot write '" + path + "': no image format for this extension (" + OIIO::geterror() + ")");
  OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height),
                       static_cast<int>(image.channels), oiio_type(image.type));
  // OIIO divides colour by alpha when writing a PNG unless told the pixels are straight already.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(path, spec)) throw Error("cannot write '" + path + "': " + out->geterror());
  if (!out->write_image(oiio_type(image.type), image.pixels.data()))
    throw Error("cannot write '" + path + "': " + out->geterror());
  if (!out->close()) throw Error("cannot write '" + path + "': " + out->geterror());
}

HostImage read_image(const std::string& path, PixelType type) {
  if (!std::filesystem::exists(path)) throw Error("image '" + path + "' does not exist");
  // Straight alpha, as stored: OIIO would premultiply a PNG's colour by alpha otherwise, and
  // write_image then read_image would not give back the same pixels.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path, &config);
  if (!in) throw Error("image '" + path + "' could not be opened: " + OIIO::geterror());
  return read_rgba(*in, type, path);
}

HostImage decode_image(const std::byte* data, std::size_t size, const std::string& name) {
  // OIIO picks the codec from the file name's extension; glTF embeds PNG or JPEG.
  // OIIO's default here: colour premultiplied by alpha (unlike read_image); the FlightHelmet's
  // lenses and goldens depend on it.
  for (const char* ext : {".png", ".jpg"}) {
    OIIO::Filesystem::IOMemReader reader(data, size);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(std::string("embedded") + ext, nullptr, &reader);
    if (in) return read_rgba(*in, PixelType::u8, name);
    (void)OIIO::geterror();  // clear the failed attempt's message
  }
  throw Error("image '" + name + "' is neither a readable PNG nor JPEG");
}

}  // namespace halogen::render
