// See golden.h.
#include "halogen/testing/golden.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "halogen/render/vk_check.h"

namespace halogen::testing {
namespace {

OIIO::ImageBuf to_imagebuf(const render::HostImage& img) {
  const OIIO::TypeDesc type = img.type == render::PixelType::u8    ? OIIO::TypeDesc::UINT8
                              : img.type == render::PixelType::f16 ? OIIO::TypeDesc::HALF
                                                                   : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(static_cast<int>(img.width), static_cast<int>(img.height), static_cast<int>(img.channels), type);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI::All(), type, img.pixels.data());
  return buf;
}

std::string size_of(const render::HostImage& i) { return std::to_string(i.width) + "x" + std::to_string(i.height); }

bool update_requested() {
  const char* v = std::getenv("HALOGEN_UPDATE_GOLDENS");
  return v && *v && std::string(v) != "0";
}

}  // namespace

std::string golden_dir() {
  if (const char* d = std::getenv("HALOGEN_GOLDEN_DIR"); d && *d) return d;
  return HALOGEN_DEFAULT_GOLDEN_DIR;
}

std::string test_output_dir() { return HALOGEN_TEST_OUTPUT_DIR; }

CompareReport compare_images(const render::HostImage& rendered, const render::HostImage& golden,
                             const GoldenThresholds& t) {
  CompareReport r;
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

void write_diff_image(const render::HostImage& a, const render::HostImage& b, float gain, const std::string& path) {
  OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(to_imagebuf(a), to_imagebuf(b));
  diff = OIIO::ImageBufAlgo::mul(diff, gain);
  const int channels = diff.nchannels();
  if (channels == 4) {  // an opaque diff is easier to look at
    const int order[] = {0, 1, 2, -1};
    const float fill[] = {0, 0, 0, 1};
    diff = OIIO::ImageBufAlgo::channels(diff, 4, order, fill);
  }
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  if (!diff.write(path, OIIO::TypeDesc::UINT8)) throw render::Error("cannot write diff image '" + path + "': " + diff.geterror());
}

CompareReport check_golden(const std::string& name, const render::HostImage& rendered, const GoldenThresholds& t) {
  const std::string path = golden_dir() + "/" + name + ".png";
  if (update_requested()) {
    CompareReport r;
    std::string before = "new golden";
    bool write = true;
    if (std::filesystem::exists(path)) {
      try {
        const CompareReport old = compare_images(rendered, render::read_image(path), t);
        write = !old.passed;  // within thresholds: keep the file, so git shows only real changes
        before = old.passed ? "unchanged within thresholds, kept (" + old.message + ")" : "changed (" + old.message + ")";
      } catch (const render::Error& e) {
        before = std::string("replaced unreadable golden (") + e.what() + ")";
      }
    }
    if (write) render::write_image(rendered, path);
    r.passed = true;
    r.message = (write ? "updated golden " : "golden ") + path + ": " + before;
    std::printf("%s\n", r.message.c_str());
    return r;
  }
  CompareReport r;
  render::HostImage golden;
  try {
    golden = render::read_image(path);
  } catch (const render::Error& e) {
    r.message = std::string("golden '") + path + "' unusable: " + e.what() +
                " (create or refresh it with HALOGEN_UPDATE_GOLDENS=1, see tools/update-goldens.sh)";
  }
  if (r.message.empty()) r = compare_images(rendered, golden, t);
  if (!r.passed) {
    const std::string out = test_output_dir() + "/" + name;
    try {
      render::write_image(rendered, out + ".rendered.png");
      std::string extra = "; rendered image: " + out + ".rendered.png";
      if (!golden.empty() && golden.width == rendered.width && golden.height == rendered.height) {
        write_diff_image(rendered, golden, 10.0f, out + ".diff.png");
        extra += ", diff (x10): " + out + ".diff.png";
      }
      r.message += extra;
    } catch (const render::Error& e) {
      r.message += std::string("; could not write artefacts: ") + e.what();
    }
  }
  std::printf("golden %s: %s\n", name.c_str(), r.message.c_str());
  return r;
}

}  // namespace halogen::testing
