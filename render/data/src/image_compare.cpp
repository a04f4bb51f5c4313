// See image_compare.h.
#include "halogen/render/image_compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "halogen/render/error.h"
#include "halogen/render/srgb.h"

namespace halogen::render {
namespace {

OIIO::ImageBuf to_imagebuf(const HostImage& img) {
  const OIIO::TypeDesc type = img.type == PixelType::u8    ? OIIO::TypeDesc::UINT8
                              : img.type == PixelType::f16 ? OIIO::TypeDesc::HALF
                                                           : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(static_cast<int>(img.width), static_cast<int>(img.height), static_cast<int>(img.channels), type);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI::All(), type, img.pixels.data());
  return buf;
}

std::string size_of(const HostImage& i) { return std::to_string(i.width) + "x" + std::to_string(i.height); }

}  // namespace

ImageComparison compare_images(const HostImage& rendered, const HostImage& golden,
                             const ImageThresholds& t) {
  ImageComparison r;
  if (rendered.width != golden.width || rendered.height != golden.height || rendered.channels != golden.channels) {
    r.message = "size mismatch: rendered " + size_of(rendered) + "x" + std::to_string(rendered.channels) +
                " but golden " + size_of(golden) + "x" + std::to_string(golden.channels);
    return r;
  }
  const OIIO::ImageBuf a = to_imagebuf(rendered);
  const OIIO::ImageBuf b = to_imagebuf(golden);
  const OIIO::ImageBufAlgo::CompareResults c = OIIO::ImageBufAlgo::compare(a, b, t.fail, t.fail);
  // CompareResults::error is also set when pixels merely differ, so it is not a failure signal;
  // a broken buffer shows up in the buffers' own error state.
  if (a.has_error() || b.has_error()) {
    r.message = "comparison failed: " + a.geterror() + b.geterror();
    return r;
  }
  r.pixels = std::size_t(rendered.width) * rendered.height;
  r.failing_pixels = c.nfail;
  r.max_error = c.maxerror;
  r.mean_error = c.meanerror;
  r.psnr = c.PSNR;
  const double fail_pct = 100.0 * double(c.nfail) / double(std::max<std::size_t>(r.pixels, 1));
  char line[256];
  std::snprintf(line, sizeof line, "PSNR %.2f dB, %zu of %zu pixels above %.4f (%.4f %%, limit %.4f %%), max error %.4f (hard limit %.4f)",
                r.psnr, r.failing_pixels, r.pixels, t.fail, fail_pct, t.fail_percent, r.max_error, t.hard_fail);
  r.message = line;
  r.passed = fail_pct <= t.fail_percent && r.max_error <= t.hard_fail;
  return r;
}

void write_diff_image(const HostImage& a, const HostImage& b, float gain, const std::string& path) {
  OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(to_imagebuf(a), to_imagebuf(b));
  diff = OIIO::ImageBufAlgo::mul(diff, gain);
  const int channels = diff.nchannels();
  if (channels == 4) {  // an opaque diff is easier to look at
    const int order[] = {0, 1, 2, -1};
    const float fill[] = {0, 0, 0, 1};
    diff = OIIO::ImageBufAlgo::channels(diff, 4, order, fill);
  }
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  if (!diff.write(path, OIIO::TypeDesc::UINT8)) throw Error("cannot write diff image '" + path + "': " + diff.geterror());
}

HostImage resize_image(const HostImage& image, uint32_t w, uint32_t h) {
  const OIIO::ImageBuf src = to_imagebuf(image);
  OIIO::ImageBuf dst(OIIO::ImageSpec(static_cast<int>(w), static_cast<int>(h), static_cast<int>(image.channels),
                                     src.spec().format));
  if (!OIIO::ImageBufAlgo::resample(dst, src, /*interpolate=*/true))
    throw Error("cannot resample an image to " + std::to_string(w) + "x" + std::to_string(h) + ": " + dst.geterror());
  HostImage out;
  out.width = w;
  out.height = h;
  out.channels = image.channels;
  out.type = image.type;
  out.pixels.resize(std::size_t(w) * h * image.bytes_per_pixel());
  if (!dst.get_pixels(OIIO::ROI::All(), src.spec().format, out.pixels.data()))
    throw Error("cannot read a resampled image: " + dst.geterror());
  return out;
}

HostImage downsample_box(const HostImage& image, uint32_t factor) {
  if (image.type != PixelType::u8 || image.channels == 0 || image.channels > 4)
    throw Error("downsample_box: needs an 8-bit image of 1 to 4 channels");
  if (factor == 0 || image.width % factor != 0 || image.height % factor != 0)
    throw Error("downsample_box: " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                " does not divide by " + std::to_string(factor));
  std::array<float, 256> linear{};
  for (int i = 0; i < 256; ++i) linear[std::size_t(i)] = srgb8_to_linear(static_cast<uint8_t>(i));
  HostImage out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.channels = image.channels;
  out.type = PixelType::u8;
  out.pixels.resize(std::size_t(out.width) * out.height * out.channels);
  const auto* in = reinterpret_cast<const uint8_t*>(image.pixels.data());
  const float scale = 1.0f / float(factor * factor);
  const bool has_alpha = image.channels == 4 || image.channels == 2;
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t x = 0; x < out.width; ++x)
      for (uint32_t c = 0; c < out.channels; ++c) {
        const bool alpha = has_alpha && c == out.channels - 1;
        float sum = 0.0f;
        for (uint32_t dy = 0; dy < factor; ++dy)
          for (uint32_t dx = 0; dx < factor; ++dx) {
            const uint8_t v = in[(std::size_t(y * factor + dy) * image.width + x * factor + dx) * image.channels + c];
            sum += alpha ? float(v) / 255.0f : linear[v];
          }
        const float mean = sum * scale;
        out.pixels[(std::size_t(y) * out.width + x) * out.channels + c] =
            static_cast<std::byte>(alpha ? uint8_t(std::lround(mean * 255.0f)) : linear_to_srgb8(mean));
      }
  return out;
}

}  // namespace halogen::render
