// Tests of the golden comparer itself: it must pass what is equal within 8-bit noise and fail
// what a person would call different.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/vk_check.h"
#include "halogen/testing/golden.h"

namespace halogen::testing {
namespace {

// A 64x48 RGBA8 test card: smooth gradients plus a high-contrast checker, so shifts show.
render::HostImage test_card(uint32_t w = 64, uint32_t h = 48, int shift_x = 0) {
  render::HostImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(std::size_t(w) * h * 4);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const int sx = static_cast<int>(x) - shift_x;
      std::byte* p = img.pixels.data() + (std::size_t(y) * w + x) * 4;
      const bool check = ((sx >> 2) ^ (static_cast<int>(y) >> 2)) & 1;
      p[0] = std::byte(static_cast<uint8_t>(check ? 230 : 20));
      p[1] = std::byte(static_cast<uint8_t>((sx * 4) & 255));
      p[2] = std::byte(static_cast<uint8_t>(y * 5));
      p[3] = std::byte{255};
    }
  return img;
}

TEST(GoldenCompare, IdenticalImagesPass) {
  const CompareReport r = compare_images(test_card(), test_card());
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_EQ(r.failing_pixels, 0u);
  EXPECT_EQ(r.max_error, 0.0);
}

TEST(GoldenCompare, OnePixelOffByOneStepPasses) {
  render::HostImage a = test_card();
  a.pixels[(10 * 64 + 10) * 4 + 1] = std::byte(static_cast<uint8_t>(uint8_t(a.pixels[(10 * 64 + 10) * 4 + 1]) + 1));
  const CompareReport r = compare_images(a, test_card());
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NEAR(r.max_error, 1.0 / 255.0, 1e-6);
  EXPECT_EQ(r.failing_pixels, 0u);
}

TEST(GoldenCompare, ImageShiftedByTwoPixelsFails) {
  const CompareReport r = compare_images(test_card(64, 48, 2), test_card());
  EXPECT_FALSE(r.passed) << r.message;
  EXPECT_GT(r.failing_pixels, 64u * 48u / 10u) << r.message;
}

TEST(GoldenCompare, DifferentSizeFailsWithClearMessage) {
  const CompareReport r = compare_images(test_card(64, 48), test_card(48, 64));
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("size mismatch"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("64x48"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("48x64"), std::string::npos) << r.message;
}

TEST(GoldenCompare, FewPixelsBeyondHardFailFail) {
  render::HostImage a = test_card();
  a.pixels[0] = std::byte{255};  // one pixel channel off by 235/255 > hard fail 0.25
  const CompareReport r = compare_images(a, test_card());
  EXPECT_FALSE(r.passed) << r.message;
  EXPECT_EQ(r.failing_pixels, 1u);
}

class GoldenFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(test_output_dir()) / "golden-compare-fixture";
    std::filesystem::create_directories(dir_);
    setenv("HALOGEN_GOLDEN_DIR", dir_.c_str(), 1);
    unsetenv("HALOGEN_UPDATE_GOLDENS");
  }
  void TearDown() override {
    unsetenv("HALOGEN_GOLDEN_DIR");
    unsetenv("HALOGEN_GOLDEN_STRICT");
    unsetenv("HALOGEN_UPDATE_GOLDENS");
  }
  std::filesystem::path dir_;
};

TEST_F(GoldenFiles, MissingGoldenFailsNamingTheFileAndTheUpdateCommand) {
  std::filesystem::remove(dir_ / "absent.png");
  const CompareReport r = check_golden("absent", test_card());
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("absent.png"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("HALOGEN_UPDATE_GOLDENS"), std::string::npos) << r.message;
}

TEST_F(GoldenFiles, CorruptGoldenFailsWithClearMessage) {
  std::ofstream(dir_ / "corrupt.png") << "this is not a PNG";
  const CompareReport r = check_golden("corrupt", test_card());
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.message.find("corrupt.png"), std::string::npos) << r.message;
}

TEST_F(GoldenFiles, UpdateWritesGoldenOnlyWhenAsked) {
  std::filesystem::remove(dir_ / "card.png");
  EXPECT_FALSE(check_golden("card", test_card()).passed);  // no silent creation
  EXPECT_FALSE(std::filesystem::exists(dir_ / "card.png"));
  setenv("HALOGEN_UPDATE_GOLDENS", "1", 1);
  EXPECT_TRUE(check_golden("card", test_card()).passed);
  unsetenv("HALOGEN_UPDATE_GOLDENS");
  EXPECT_TRUE(check_golden("card", test_card()).passed);
  const CompareReport shifted = check_golden("card", test_card(64, 48, 2));
  EXPECT_FALSE(shifted.passed);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(test_output_dir()) / "card.rendered.png"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(test_output_dir()) / "card.diff.png"));
}

// HALOGEN_GOLDEN_STRICT=1 (tools/golden-identity.sh): one step of one channel fails what the
// thresholds pass, and updating rewrites a golden the thresholds would have kept.
TEST_F(GoldenFiles, StrictModeFailsAnyDifferenceAndUpdatesOnIt) {
  std::filesystem::remove(dir_ / "strict.png");  // a run before left its last golden
  setenv("HALOGEN_UPDATE_GOLDENS", "1", 1);
  EXPECT_TRUE(check_golden("strict", test_card()).passed);
  unsetenv("HALOGEN_UPDATE_GOLDENS");
  render::HostImage nudged = test_card();
  nudged.pixels[(10 * 64 + 10) * 4 + 1] = std::byte(static_cast<uint8_t>(uint8_t(nudged.pixels[(10 * 64 + 10) * 4 + 1]) + 1));
  EXPECT_TRUE(check_golden("strict", nudged).passed);  // within the default thresholds
  setenv("HALOGEN_GOLDEN_STRICT", "1", 1);
  EXPECT_TRUE(check_golden("strict", test_card()).passed);
  EXPECT_FALSE(check_golden("strict", nudged).passed);
  setenv("HALOGEN_UPDATE_GOLDENS", "1", 1);
  EXPECT_TRUE(check_golden("strict", nudged).passed);  // rewritten: strictly, it changed
  unsetenv("HALOGEN_UPDATE_GOLDENS");
  EXPECT_TRUE(check_golden("strict", nudged).passed);
  EXPECT_FALSE(check_golden("strict", test_card()).passed);
  unsetenv("HALOGEN_GOLDEN_STRICT");
}

}  // namespace
}  // namespace halogen::testing
