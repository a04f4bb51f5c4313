// The image error metrics (render/image_error.h) on synthetic images whose answers are known:
// FLIP is 0 for identical images and near 1 for black against white (exactly 1 for green
// against blue, the colour pipeline's maximum); it grows with the size of an edit; as checks get
// finer it loses a blue-yellow pattern much faster than a light-dark one (the contrast
// sensitivity functions: 4-pixel blue-yellow checks keep 14 % of their 16-pixel error,
// light-dark ones 51 %); a one-pixel change stays local; one 8-bit step in a flat area is 0.03.
// PSNR and the max difference are exact.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "halogen/render/image_compare.h"
#include "halogen/render/image_error.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

HostImage solid(uint32_t w, uint32_t h, uint8_t r, uint8_t g, uint8_t b) {
  HostImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(std::size_t(w) * h * 4);
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i) {
    img.pixels[i * 4 + 0] = std::byte(r);
    img.pixels[i * 4 + 1] = std::byte(g);
    img.pixels[i * 4 + 2] = std::byte(b);
    img.pixels[i * 4 + 3] = std::byte(255);
  }
  return img;
}

void set(HostImage& img, uint32_t x, uint32_t y, uint8_t r, uint8_t g, uint8_t b) {
  std::byte* p = &img.pixels[(std::size_t(y) * img.width + x) * 4];
  p[0] = std::byte(r), p[1] = std::byte(g), p[2] = std::byte(b);
}

// A smooth test picture: gradients and a few shapes, so edits land on edges and flat areas alike.
HostImage picture(uint32_t w = 96, uint32_t h = 64) {
  HostImage img = solid(w, h, 0, 0, 0);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const bool disc = (x - 30.0) * (x - 30.0) + (y - 30.0) * (y - 30.0) < 300.0;
      const bool bar = x > 60 && x < 80;
      set(img, x, y, uint8_t(disc ? 220 : 40 + x), uint8_t(bar ? 200 : 60 + y), uint8_t(disc ? 40 : 120));
    }
  return img;
}

HostImage with_noise(const HostImage& img, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma * 255.0);
  HostImage out = img;
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    out.pixels[i] = std::byte(uint8_t(std::clamp(std::lround(double(uint8_t(out.pixels[i])) + n(rng)), 0l, 255l)));
  }
  return out;
}

TEST(Flip, IdenticalImagesGiveZero) {
  const HostImage a = picture();
  const FlipResult r = flip(a, a);
  EXPECT_EQ(r.mean, 0.0);
  EXPECT_EQ(r.max, 0.0);
  EXPECT_EQ(r.p99, 0.0);
  EXPECT_EQ(r.map.size(), std::size_t(96 * 64));
  EXPECT_TRUE(std::isinf(psnr(a, a)));
  EXPECT_EQ(max_channel_difference(a, a), 0);
}

TEST(Flip, BlackAgainstWhiteIsNearlyTheLargestError) {
  const FlipResult r = flip(solid(32, 32, 0, 0, 0), solid(32, 32, 255, 255, 255));
  EXPECT_GT(r.mean, 0.9);
  EXPECT_LE(r.max, 1.0);
  // Green against blue is the colour pipeline's own maximum (cmax): the error reaches 1.
  EXPECT_NEAR(flip(solid(32, 32, 0, 255, 0), solid(32, 32, 0, 0, 255)).mean, 1.0, 1e-4);
}

TEST(Flip, GrowsWithTheSizeOfTheEdit) {
  const HostImage a = picture();
  double last = 0.0;
  for (double sigma : {0.01, 0.03, 0.08, 0.2}) {
    const FlipResult r = flip(a, with_noise(a, sigma, 7));
    EXPECT_GT(r.mean, last) << "noise sigma " << sigma;
    EXPECT_GE(r.p99, r.mean);
    last = r.mean;
  }
  // PSNR falls as the noise grows.
  EXPECT_GT(psnr(a, with_noise(a, 0.01, 7)), psnr(a, with_noise(a, 0.08, 7)));
}

// The CSFs: a checkerboard against its mean colour, at 4-pixel and 16-pixel checks. Finer
// checks are harder to see in both channels, but the eye resolves chromatic detail less finely
// than achromatic detail (the paper's contrast sensitivity functions: blue-yellow has the
// widest filter), so going from coarse to fine costs a blue-yellow pattern much more of its
// visibility than a light-dark one. Both patterns sit on the same grey (linear 0.2): light-dark
// checks are linear 0.1 and 0.3; blue-yellow checks differ only in CIE Z (Y and X held), which
// is the opponent space's blue-yellow axis alone.
double checker_error(uint32_t check, const uint8_t (&a)[3], const uint8_t (&b)[3], const uint8_t (&mean)[3]) {
  HostImage img = solid(64, 64, 0, 0, 0);
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const uint8_t(&c)[3] = (x / check + y / check) % 2 ? a : b;
      set(img, x, y, c[0], c[1], c[2]);
    }
  return flip(img, solid(64, 64, mean[0], mean[1], mean[2])).mean;
}

TEST(Flip, FineChromaticDetailFadesFasterThanFineAchromaticDetail) {
  // sRGB of XYZ (0.19, 0.2, 0.218 -+ 0.1) and of linear grey 0.1 / 0.3; the mean is grey 124.
  const uint8_t dark[3] = {89, 89, 89}, light[3] = {149, 149, 149}, grey[3] = {124, 124, 124};
  const uint8_t blueish[3] = {108, 125, 150}, yellowish[3] = {137, 122, 87};
  const double bw_fine = checker_error(4, light, dark, grey), bw_coarse = checker_error(16, light, dark, grey);
  const double by_fine = checker_error(4, blueish, yellowish, grey), by_coarse = checker_error(16, blueish, yellowish, grey);
  std::printf("checkers against their mean, 4 px / 16 px: light-dark %.4f / %.4f, blue-yellow %.4f / %.4f\n", bw_fine,
              bw_coarse, by_fine, by_coarse);
  EXPECT_LT(bw_fine, bw_coarse);
  EXPECT_LT(by_fine, by_coarse);
  EXPECT_LT(by_fine / by_coarse, 0.5 * (bw_fine / bw_coarse));
}

TEST(Flip, AOnePixelChangeStaysLocal) {
  const HostImage a = solid(64, 64, 128, 128, 128);
  HostImage b = a;
  set(b, 32, 32, 255, 255, 255);
  const FlipResult r = flip(a, b);
  EXPECT_GT(r.map[32 * 64 + 32], 0.05f);
  EXPECT_EQ(r.map[2 * 64 + 2], 0.0f) << "a corner 30 pixels away moved";
  EXPECT_LT(r.p99, r.max);
  EXPECT_EQ(max_channel_difference(a, b), 127);
}

TEST(Flip, OneEightBitStepInAFlatAreaIsAlmostInvisible) {
  const HostImage a = solid(48, 48, 120, 120, 120), b = solid(48, 48, 121, 121, 121);
  const FlipResult r = flip(a, b);
  EXPECT_GT(r.mean, 0.0);
  EXPECT_LT(r.mean, 0.05);
  EXPECT_EQ(max_channel_difference(a, b), 1);
  EXPECT_NEAR(psnr(a, b), 20.0 * std::log10(255.0), 1e-9);  // MSE = 1
}

TEST(Flip, RefusesImagesOfDifferentSizes) {
  try {
    flip(solid(8, 8, 0, 0, 0), solid(9, 8, 0, 0, 0));
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sizes differ (8x8 and 9x8)"), std::string::npos) << e.what();
  }
}

// resize_image (the error benchmark's upsampling of lower-resolution frames): bilinear, so a
// black-to-white pair of pixels becomes a ramp, and a flat image stays flat.
TEST(ResizeImage, InterpolatesBilinearlyAndKeepsFlatImagesFlat) {
  HostImage pair = solid(2, 1, 0, 0, 0);
  set(pair, 1, 0, 255, 255, 255);
  const HostImage wide = resize_image(pair, 8, 1);
  ASSERT_EQ(wide.width, 8u);
  ASSERT_EQ(wide.height, 1u);
  int last = -1;
  for (uint32_t x = 0; x < 8; ++x) {
    const int v = int(uint8_t(wide.pixels[x * 4]));
    EXPECT_GE(v, last) << "not a ramp at x = " << x;
    last = v;
  }
  EXPECT_LT(int(uint8_t(wide.pixels[0])), 40);
  EXPECT_GT(int(uint8_t(wide.pixels[7 * 4])), 215);
  const HostImage flat = resize_image(solid(5, 3, 90, 140, 30), 20, 12);
  EXPECT_EQ(flat.pixels, solid(20, 12, 90, 140, 30).pixels);
}

// A supersampled render's reference: blocks averaged in linear light. Half black and half
// white is linear 0.5, sRGB code 188 (not 128, the mean of the codes); alpha is averaged as it is.
TEST(DownsampleBox, AveragesEachBlockInLinearLight) {
  HostImage img = solid(4, 2, 0, 0, 0);
  set(img, 0, 0, 255, 255, 255);
  set(img, 1, 1, 255, 255, 255);  // the left block: two white of four
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 2; x < 4; ++x) set(img, x, y, 90, 140, 30);  // the right block: flat
  img.pixels[3] = std::byte{0};  // the first pixel's alpha: 0, 255, 255, 255 -> 191
  const HostImage small = downsample_box(img, 2);
  ASSERT_EQ(small.width, 2u);
  ASSERT_EQ(small.height, 1u);
  const auto at = [&](uint32_t x, uint32_t c) { return std::to_integer<int>(small.pixels[x * 4 + c]); };
  EXPECT_EQ(at(0, 0), 188);
  EXPECT_EQ(at(0, 1), 188);
  EXPECT_EQ(at(0, 3), 191);
  EXPECT_EQ(at(1, 0), 90);
  EXPECT_EQ(at(1, 1), 140);
  EXPECT_EQ(at(1, 2), 30);
  EXPECT_EQ(at(1, 3), 255);
  EXPECT_THROW(downsample_box(solid(5, 4, 0, 0, 0), 2), Error);
}

}  // namespace
}  // namespace halogen::render
