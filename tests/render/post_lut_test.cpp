// Post-processing on the CPU (issue 23, ctest label post): the tone curves' documented
// properties, the colour-correction LUT against the curves applied analytically, the LUT bake
// as jobs (any worker count, the same bits), and the scene file's "post" block.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/error.h"
#include "halogen/render/post.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/shared/post_encoding.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::render {
namespace {

using encoding::kToneAces;
using encoding::kToneClamp;
using encoding::kToneReinhard;
using encoding::tone_channel;

TEST(PostCurves, ClampIsTheOutputPassesMinimumWithOne) {
  for (float x : {0.0f, 0.25f, 0.999f, 1.0f, 1.5f, 2.0f, 100.0f}) EXPECT_EQ(tone_channel(x, kToneClamp, 2.0f), std::min(x, 1.0f));
}

TEST(PostCurves, ReinhardStartsWithSlopeOneMapsTheWhitePointToOneAndRisesMonotonically) {
  for (float white : {1.0f, 2.0f, 11.0f, 1000.0f}) {
    EXPECT_EQ(tone_channel(0.0f, kToneReinhard, white), 0.0f);
    EXPECT_NEAR(tone_channel(white, kToneReinhard, white), 1.0f, 1e-6f) << white;
    EXPECT_NEAR(tone_channel(1e-4f, kToneReinhard, white) / 1e-4f, 1.0f, 1e-3f) << white;  // slope 1 at black
    EXPECT_EQ(tone_channel(2.0f * white, kToneReinhard, white), 1.0f);                       // clamped above
    float last = 0.0f;
    for (int i = 1; i <= 1000; ++i) {
      const float y = tone_channel(white * float(i) / 1000.0f, kToneReinhard, white);
      ASSERT_GT(y, last) << white << " at " << i;
      last = y;
    }
  }
  // The talk's [0..2] with W = 2: 1 (the clamp's white) shows as 0.625, nothing clips below 2.
  EXPECT_NEAR(tone_channel(1.0f, kToneReinhard, 2.0f), 0.625f, 1e-6f);
}

TEST(PostCurves, AcesHasAToeAndAShoulderAndReachesWhiteNearSeven) {
  EXPECT_EQ(tone_channel(0.0f, kToneAces, 2.0f), 0.0f);
  EXPECT_LT(tone_channel(0.05f, kToneAces, 2.0f), 0.05f);  // toe: darker than linear
  EXPECT_GT(tone_channel(0.5f, kToneAces, 2.0f), 0.5f);    // then brighter than linear
  // 1 where 0.08 x^2 - 0.56 x - 0.14 = 0: x = 7.24.
  EXPECT_LT(tone_channel(7.0f, kToneAces, 2.0f), 1.0f);
  EXPECT_EQ(tone_channel(7.5f, kToneAces, 2.0f), 1.0f);
  float last = 0.0f;
  for (int i = 1; i <= 1200; ++i) {
    const float y = tone_channel(float(i) / 100.0f, kToneAces, 2.0f);
    ASSERT_GE(y, last) << i;
    last = y;
  }
}

TEST(PostCurves, SrgbEncodeAndDecodeAreInverses) {
  for (int i = 0; i <= 255; ++i) {
    const float e = float(i) / 255.0f;
    EXPECT_NEAR(encoding::srgb_encode(encoding::srgb_decode(e)), e, 2e-6f) << i;
  }
}

TEST(PostCurves, BloomPrefilterKeepsNothingBelowTheKneeAndEverythingAboveItsTop) {
  const glm::vec3 dim(0.4f), bright(3.0f, 2.0f, 1.0f);
  EXPECT_EQ(encoding::bloom_prefilter(dim, 1.0f, 0.5f), glm::vec3(0.0f));
  // Well above threshold + knee: the part above the threshold of the brightest channel, scaled.
  const glm::vec3 b = encoding::bloom_prefilter(bright, 1.0f, 0.5f);
  EXPECT_NEAR(b.x, 2.0f, 1e-5f);
  EXPECT_NEAR(b.y / b.x, 2.0f / 3.0f, 1e-5f);  // the colour's ratios are kept
}

ColorGrade strong_grade() {
  ColorGrade g;
  g.shadows = {0.05f, -0.02f, 0.1f};
  g.midtones = {1.3f, 0.9f, 0.75f};
  g.highlights = {1.1f, 0.95f, 0.8f};
  g.contrast = 1.25f;
  g.brightness = 0.03f;
  return g;
}

// The largest error over random inputs of a size^3 LUT of `g`, read as the post pass reads it
// (trilinear between texel centres), against the curves applied analytically.
float lut_error(const ColorGrade& g, uint32_t size, uint32_t samples = 20000) {
  ColorCorrection c;
  c.lut_size = size;
  c.near_grade = c.far_grade = g;
  bake_color_luts(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  float worst = 0.0f;
  for (uint32_t i = 0; i < samples; ++i) {
    const glm::vec3 e(u(rng), u(rng), u(rng));
    const glm::vec3 d = glm::abs(sample_color_lut(c.near_lut, size, e) - apply_color_grade(g, e));
    worst = std::max({worst, d.x, d.y, d.z});
  }
  return worst;
}

TEST(ColorLut, TheIdentityGradeBakesAnIdentityLutWithinRounding) {
  EXPECT_TRUE(is_identity(ColorGrade{}));
  // Trilinear interpolation of a linear function is exact: only the 8-bit rounding is left.
  for (uint32_t size : {2u, 16u, 32u}) EXPECT_LE(lut_error(ColorGrade{}, size), 0.5f / 255.0f + 1e-5f) << size;
}

TEST(ColorLut, A32CubedLutStaysWithinTwoAndAHalf255thsOfTheAnalyticCurves) {
  // Measured: 16^3 3.52/255, 32^3 1.97/255, 64^3 1.26/255 (worst of 20,000 random inputs, this
  // grade: its midtones' x^0.77 is steep at black and its contrast clamps, where trilinear
  // interpolation errs most); the 8-bit texels alone account for 0.5/255.
  const ColorGrade g = strong_grade();
  const float e16 = lut_error(g, 16), e32 = lut_error(g, 32), e64 = lut_error(g, 64);
  EXPECT_LT(e32, 2.5f / 255.0f);
  EXPECT_LT(e64, e32);
  EXPECT_LT(e32, e16);
  EXPECT_LT(e16, 5.0f / 255.0f);
  std::printf("LUT worst error (x255): 16^3 %.2f, 32^3 %.2f, 64^3 %.2f\n", e16 * 255, e32 * 255, e64 * 255);
}

TEST(ColorLut, TheGradeCurvesDoWhatTheirNamesSay) {
  ColorGrade lift;
  lift.shadows = glm::vec3(0.2f);
  EXPECT_NEAR(apply_color_grade(lift, glm::vec3(0.0f)).x, 0.2f, 1e-6f);  // black lifted
  EXPECT_NEAR(apply_color_grade(lift, glm::vec3(1.0f)).x, 1.0f, 1e-6f);  // white kept
  ColorGrade gain;
  gain.highlights = glm::vec3(0.5f);
  EXPECT_NEAR(apply_color_grade(gain, glm::vec3(1.0f)).x, 0.5f, 1e-6f);
  EXPECT_NEAR(apply_color_grade(gain, glm::vec3(0.0f)).x, 0.0f, 1e-6f);
  ColorGrade gamma;
  gamma.midtones = glm::vec3(2.0f);
  EXPECT_NEAR(apply_color_grade(gamma, glm::vec3(0.25f)).x, 0.5f, 1e-6f);  // 0.25^(1/2)
  ColorGrade contrast;
  contrast.contrast = 2.0f;
  EXPECT_NEAR(apply_color_grade(contrast, glm::vec3(0.5f)).x, 0.5f, 1e-6f);  // pivot kept
  EXPECT_NEAR(apply_color_grade(contrast, glm::vec3(0.6f)).x, 0.7f, 1e-6f);
  ColorGrade bright;
  bright.brightness = 0.1f;
  EXPECT_NEAR(apply_color_grade(bright, glm::vec3(0.3f)).x, 0.4f, 1e-6f);
}

std::vector<uint32_t> bake_on_jobs(uint32_t workers, ColorCorrection c) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  const jobs::JobStatus status = scheduler.run_main([&] { gameplay::bake_color_luts(scheduler, c, 1); });
  EXPECT_TRUE(status.ok()) << status.message;
  std::vector<uint32_t> both = c.near_lut;
  both.insert(both.end(), c.far_lut.begin(), c.far_lut.end());
  return both;
}

TEST(ColorLut, TheLutJobBakesTheSameBitsWithOneAndTwoWorkersAsOneThread) {
  ColorCorrection c;
  c.enabled = true;
  c.near_grade = strong_grade();
  c.far_grade.shadows = glm::vec3(0.0f, 0.05f, 0.1f);
  c.far_grade.contrast = 0.8f;
  c.lut_size = 32;
  ColorCorrection direct = c;
  bake_color_luts(direct);
  std::vector<uint32_t> expected = direct.near_lut;
  expected.insert(expected.end(), direct.far_lut.begin(), direct.far_lut.end());
  EXPECT_EQ(bake_on_jobs(1, c), expected);
  EXPECT_EQ(bake_on_jobs(2, c), expected);
  EXPECT_NE(direct.near_lut, direct.far_lut);
}

TEST(PostSettings, OutOfRangeSettingsAreRefusedNamingTheField) {
  auto error_of = [](const PostProcess& p) {
    try {
      validate_post(p, "test");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of(PostProcess{}), "");
  PostProcess p;
  p.exposure = NAN;
  EXPECT_NE(error_of(p).find("post.exposure"), std::string::npos);
  p = {};
  p.bloom.levels = 7;
  EXPECT_NE(error_of(p).find("post.bloom.levels"), std::string::npos);
  p = {};
  p.color.lut_size = 65;
  EXPECT_NE(error_of(p).find("post.color.lut_size"), std::string::npos);
  p = {};
  p.color.far_depth = p.color.near_depth;
  EXPECT_NE(error_of(p).find("near_depth < far_depth"), std::string::npos);
  p = {};
  p.color.near_grade.midtones.y = 0.0f;
  EXPECT_NE(error_of(p).find("post.color.near.midtones"), std::string::npos);
  EXPECT_FALSE(post_active(PostProcess{}));
  p = {};
  p.tone = ToneCurve::aces;
  EXPECT_TRUE(post_active(p));
}

std::string write_scene(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "halogen_post_scenes";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string load_error(const std::string& path) {
  try {
    load_scene_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(PostSettings, TheSceneFilesPostBlockFillsTheFramesSettingsAndBakesItsLuts) {
  const LoadedScene scene = load_scene_file(write_scene("post.json", R"({
    "post": {"exposure": 1.5, "tone": "reinhard", "white": 3,
             "bloom": {"threshold": 0.9, "intensity": 0.5, "levels": 4},
             "color": {"near": {"shadows": [0.1, 0, 0], "contrast": 1.2}, "far": {"brightness": -0.1},
                       "near_depth": 3, "far_depth": 20, "lut_size": 16},
             "grain": {"intensity": 0.05}, "motion_blur": {"shutter": 0.75},
             "dof": {"focus_distance": 8, "focus_range": 3, "max_radius_px": 12},
             "lens": {"ghosts": 6, "halo_radius": 0.3}}})"));
  const PostProcess& p = scene.post;
  EXPECT_EQ(p.exposure, 1.5f);
  EXPECT_EQ(p.tone, ToneCurve::reinhard);
  EXPECT_EQ(p.white, 3.0f);
  EXPECT_TRUE(p.bloom.enabled);
  EXPECT_EQ(p.bloom.levels, 4u);
  EXPECT_TRUE(p.color.enabled);
  EXPECT_EQ(p.color.near_grade.shadows, glm::vec3(0.1f, 0.0f, 0.0f));
  EXPECT_EQ(p.color.far_grade.brightness, -0.1f);
  EXPECT_EQ(p.color.far_grade.contrast, 1.2f);  // "far" starts from "near"
  EXPECT_EQ(p.color.lut_size, 16u);
  EXPECT_TRUE(p.grain.enabled);
  EXPECT_TRUE(p.motion_blur.enabled);
  EXPECT_EQ(p.motion_blur.shutter, 0.75f);
  EXPECT_TRUE(p.dof.enabled);
  EXPECT_EQ(p.dof.focus_distance, 8.0f);
  EXPECT_EQ(p.dof.focus_range, 3.0f);
  EXPECT_EQ(p.dof.max_radius_px, 12.0f);
  EXPECT_TRUE(p.lens.enabled);
  EXPECT_EQ(p.lens.ghosts, 6u);
  EXPECT_EQ(p.lens.halo_radius, 0.3f);
  const FrameDescription f = frame_for_scene(scene, 1.0f);
  EXPECT_EQ(f.post.color.near_lut.size(), 16u * 16u * 16u);
  EXPECT_EQ(f.post.color.far_lut.size(), 16u * 16u * 16u);
  // Without a "post", nothing is on.
  EXPECT_FALSE(post_active(load_scene_file(write_scene("plain.json", "{}")).post));
  // "enabled": false keeps an effect's settings but off.
  EXPECT_FALSE(load_scene_file(write_scene("off.json", R"({"post": {"bloom": {"enabled": false}}})")).post.bloom.enabled);
}

TEST(PostSettings, ABadPostBlockFailsTheLoadNamingTheFileAndTheKey) {
  EXPECT_NE(load_error(write_scene("b1.json", R"({"post": 3})")).find("post: expected an object"), std::string::npos);
  EXPECT_NE(load_error(write_scene("b2.json", R"({"post": {"tone": "filmic"}})")).find("unknown tone curve 'filmic'"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b3.json", R"({"post": {"bloom": {"levels": 9}}})")).find("post.bloom.levels"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b4.json", R"({"post": {"color": {"near_depth": 10, "far_depth": 5}}})"))
                .find("post.color.far_depth: must be greater than near_depth"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b5.json", R"({"post": {"color": {"near": {"midtones": [1, 0, 1]}}}})"))
                .find("post.color.near.midtones"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b6.json", R"({"post": {"grain": {"enabled": 1}}})")).find("post.grain.enabled"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b7.json", R"({"post": {"exposure": -1}})")).find("b7.json"), std::string::npos);
  EXPECT_NE(load_error(write_scene("b8.json", R"({"post": {"dof": {"max_radius_px": 40}}})")).find("post.dof.max_radius_px"),
            std::string::npos);
  EXPECT_NE(load_error(write_scene("b9.json", R"({"post": {"lens": {"ghosts": 0}}})")).find("post.lens.ghosts"),
            std::string::npos);
}

}  // namespace
}  // namespace halogen::render
