// Image error metrics for "what does this optimisation cost in image error": LDR-FLIP
// (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating Images"), implemented
// here from the paper, plus PSNR and the largest per-channel difference. Inputs are
// sRGB-encoded RGBA8 images of the same size (what DeferredRenderer::read_output gives); alpha
// is ignored.
//
// FLIP, per pixel, in [0, 1]:
//   colour: both images go to the opponent space YCxCz (linear, D65). Each channel is
//     filtered with its contrast sensitivity function (Gaussians in visual degrees, a sum of
//     two for blue-yellow), which removes what an observer at `pixels_per_degree` cannot
//     resolve. The result is clamped to the linear-RGB cube, taken to Hunt-adjusted L*a*b*
//     (a*, b* scaled by L*/100), and compared with the HyAB distance |dL| + |dab|. That
//     distance is raised to 0.7 and remapped to [0, 1]: below 0.4 of the largest possible
//     difference (green vs blue) onto [0, 0.95], the rest onto (0.95, 1].
//   features: edges (first derivative of a Gaussian) and points (second derivative) of the
//     normalised luminance, with sigma = 0.5 * 0.082 degrees; the feature error is
//     (max(|d|edges||, |d|points||) / sqrt 2)^0.5.
//   FLIP = colour^(1 - feature): a difference at an edge or point counts more.
// The mean is the headline figure; the 99th percentile catches local breakage that a mean
// over a large image hides.
#pragma once

#include <cstddef>
#include <vector>

#include "halogen/render/host_image.h"

namespace halogen::render {

// A 0.7 m wide 4K monitor seen from 0.7 m, the paper's default observer.
constexpr float kFlipDefaultPixelsPerDegree = 67.0206f;

struct FlipResult {
  std::vector<float> map;  // per pixel, row-major, top row first
  uint32_t width = 0, height = 0;
  double mean = 0.0;
  double p99 = 0.0;  // 99th percentile
  double max = 0.0;
};

// Throws render::Error when the sizes differ or an image is not RGBA8.
FlipResult flip(const HostImage& reference, const HostImage& test, float pixels_per_degree = kFlipDefaultPixelsPerDegree);

// PSNR over RGB in dB (8-bit peak 255); +infinity for identical images.
double psnr(const HostImage& reference, const HostImage& test);
// The largest |a - b| over RGB of all pixels, in 8-bit steps (0..255).
int max_channel_difference(const HostImage& reference, const HostImage& test);

// A FLIP map as an image a person can look at: error 0 black, through red and yellow, to 1
// white (RGBA8, sRGB-encoded).
HostImage flip_heat_map(const FlipResult& result);

}  // namespace halogen::render
