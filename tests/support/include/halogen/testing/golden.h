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
#include "halogen/render/image_compare.h"

namespace halogen::testing {

// The comparison itself is render/image_compare.h (shared with the replay frame checks).
using GoldenThresholds = render::ImageThresholds;
using CompareReport = render::ImageComparison;
using render::compare_images;
using render::write_diff_image;

// Compares `rendered` with tests/golden/<name>.png, writing artefacts on failure; with
// HALOGEN_UPDATE_GOLDENS=1 writes the golden instead and reports what changed.
CompareReport check_golden(const std::string& name, const render::HostImage& rendered,
                           const GoldenThresholds& thresholds = {});

std::string golden_dir();
std::string test_output_dir();

}  // namespace halogen::testing
