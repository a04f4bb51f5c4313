// Image comparison with idiff's semantics, through OpenImageIO's ImageBufAlgo::compare: the one
// definition the golden-image tests (tests/support/golden.h) and the replay frame checks
// (halogen_replay) both use; and the other ImageBufAlgo operations those and the benchmarks
// need (difference images, resampling).
//   a pixel fails when any channel differs by more than `fail`;
//   the comparison fails when more than `fail_percent` % of pixels fail, or any channel of any
//   pixel differs by more than `hard_fail`.
// Values are in [0, 1] (an 8-bit step is 1/255).
#pragma once

#include <cstddef>
#include <string>

#include "halogen/render/host_image.h"

namespace halogen::render {

struct ImageThresholds {
  float fail = 0.02f;          // per channel
  float fail_percent = 0.1f;   // % of pixels allowed above `fail`
  float hard_fail = 0.25f;     // no channel may differ more than this
};

struct ImageComparison {
  bool passed = false;
  std::string message;  // one line: why it failed, or the figures when it passed
  double psnr = 0.0;
  double max_error = 0.0;
  double mean_error = 0.0;
  std::size_t failing_pixels = 0;
  std::size_t pixels = 0;
};

// Compares two in-memory images; sizes must match (a clear message otherwise).
ImageComparison compare_images(const HostImage& rendered, const HostImage& golden, const ImageThresholds& thresholds = {});

// Writes |a - b| * gain (alpha forced to 1) to `path` (PNG); a and b must have the same size.
void write_diff_image(const HostImage& a, const HostImage& b, float gain, const std::string& path);

// `image` resampled to w x h with bilinear interpolation (ImageBufAlgo::resample), same type.
HostImage resize_image(const HostImage& image, uint32_t w, uint32_t h);

// An 8-bit sRGB image (1 to 4 channels) reduced by `factor` in each direction, each output
// pixel the mean of its factor x factor block in linear light, encoded again (alpha averaged
// as it is): a supersampled render's reference image. The size must divide by `factor`.
HostImage downsample_box(const HostImage& image, uint32_t factor);

}  // namespace halogen::render
