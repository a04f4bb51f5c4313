// See image_compare.h.
#include "halogen/render/image_compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "halogen/render/error.h"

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

}  // namespace halogen::render
