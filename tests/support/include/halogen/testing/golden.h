// The golden-image harness: compares a rendered HostImage with tests/golden/NAME.png through
// OpenImageIO's ImageBufAlgo::compare, with idiff's semantics:
//   a pixel fails when any channel differs by more than `fail`;
//   the comparison fails when more than `fail_percent` % of pixels fail, or any channel of any
//   pixel differs by more than `hard_fail`.
// Values are in [0, 1] (an 8-bit step is 1/255). On failure the rendered image and an
// amplified |rendered - golden| image are written to <build>/test-output/ and their paths,
// the PSNR and the failing-pixel count are printed. Goldens change only when the test runs
// with HALOGEN_UPDATE_GOLDENS=1 (tools/update-goldens.sh), never silently.
#pragma once

#include <cstddef>
#include <string>

#include "halogen/render/host_image.h"

namespace halogen::testing {

struct GoldenThresholds {
  float fail = 0.02f;          // per channel
  float fail_percent = 0.1f;   // % of pixels allowed above `fail`
  float hard_fail = 0.25f;     // no channel may differ more than this
};

struct CompareReport {
  bool passed = false;
  std::string message;  // one line: why it failed, or the figures when it passed
  double psnr = 0.0;
  double max_error = 0.0;
  double mean_error = 0.0;
  std::size_t failing_pixels = 0;
  std::size_t pixels = 0;
};

// Compares two in-memory images; sizes must match (a clear message otherwise).
CompareReport compare_images(const render::HostImage& rendered, const render::HostImage& golden,
                             const GoldenThresholds& thresholds = {});

// Compares `rendered` with tests/golden/<name>.png, writing artefacts on failure; with
// HALOGEN_UPDATE_GOLDENS=1 writes the golden instead and reports what changed.
CompareReport check_golden(const std::string& name, const render::HostImage& rendered,
                           const GoldenThresholds& thresholds = {});

std::string golden_dir();
std::string test_output_dir();

// Writes |a - b| * gain (alpha forced to 1) to `path`; a and b must have the same size.
void write_diff_image(const render::HostImage& a, const render::HostImage& b, float gain, const std::string& path);

}  // namespace halogen::testing
