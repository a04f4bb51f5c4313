// Post-processing on the device (issue 23, ctest label post): what the post passes write,
// checked against the formulas of post_encoding.h applied on the CPU to the frame's own RT0,
// what they cost (graph passes, recorded only when on), per-slot LUTs with frames in flight,
// grain that depends only on the frame index, and a golden per effect at fixed settings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "halogen/gameplay/extraction.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/error.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/post_encoding.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"
#include "post_rig.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;
using PostRender = VulkanTest;
using PostGolden = VulkanTest;

using namespace post_testing;

TEST_F(PostRender, WithEverythingOffNoPostPassIsRecordedAndTheOutputPassDrawsAsBefore) {
  Rig rig(context(), 160, 90);
  FrameStats stats;
  rig.render(PostProcess{}, &stats);
  ASSERT_NE(stats.pass("post"), nullptr);
  EXPECT_FALSE(stats.pass("post")->recorded);
  EXPECT_EQ(stats.pass("post")->culled, "no work: post-processing off");
  EXPECT_TRUE(stats.pass("output")->recorded);
  for (const PassStats& p : stats.passes)
    EXPECT_TRUE(p.name.rfind("bloom", 0) != 0 && p.name != "post_lut") << p.name << ": an effect that is off adds no pass";
}

TEST_F(PostRender, ExposureAndEachToneCurveMatchTheCurveAppliedToTheFramesAccumulation) {
  Rig rig(context(), 160, 90);
  for (ToneCurve curve : {ToneCurve::clamp, ToneCurve::reinhard, ToneCurve::aces}) {
    PostProcess post;
    post.exposure = 1.5f;
    post.tone = curve;
    post.white = 2.5f;
    FrameStats stats;
    HostImage rt0;
    const HostImage out = rig.render(post, &stats, &rt0);
    EXPECT_TRUE(stats.pass("post")->recorded);
    EXPECT_FALSE(stats.pass("output")->recorded);
    EXPECT_EQ(stats.pass("output")->culled, "no work: post-processing writes the display");
    // Off by one 8-bit step at most: lavapipe's pow and sRGB encode round differently from the
    // CPU's in the darks, where the curve's slope is steep (measured mean: clamp 0.054/255,
    // reinhard below it, aces 0.34/255, whose toe darkens).
    const Difference d = compare_to_expected(out, rt0, post);
    EXPECT_LE(d.worst, 1) << tone_curve_name(curve);
    EXPECT_LT(d.mean, 0.5) << tone_curve_name(curve);
    std::printf("%s: worst %d/255, mean %.3f/255\n", tone_curve_name(curve), d.worst, d.mean);
  }
}

TEST_F(PostRender, ReinhardShowsTheTalksWholeRangeWhereTheClampSaturates) {
  Rig rig(context(), 160, 90);
  PostProcess clamp;
  clamp.exposure = 1.0001f;  // on, and the clamp's image
  PostProcess reinhard;
  reinhard.tone = ToneCurve::reinhard;
  HostImage rt0;
  const HostImage clamped = rig.render(clamp, nullptr, &rt0);
  const HostImage mapped = rig.render(reinhard);
  // Where RT0 holds light in (1, 2) (around the glowing box), the clamp shows one white and
  // Reinhard (W = 2) tells the values apart below white; only 2 itself maps to 255.
  std::size_t above_one = 0, saturated = 0;
  std::set<int> levels;
  for (std::size_t p = 0; p < std::size_t(rt0.width) * rt0.height; ++p) {
    const int stored = channel(rt0, p, 0);
    if (stored <= 188 || stored >= 255) continue;  // stored 0.5 (light 1.0) is sRGB 188
    ++above_one;
    saturated += channel(clamped, p, 0) == 255;
    EXPECT_LT(channel(mapped, p, 0), 255) << p;
    levels.insert(channel(mapped, p, 0));
  }
  EXPECT_GT(above_one, 20u);
  EXPECT_EQ(saturated, above_one);
  EXPECT_GE(levels.size(), 5u);
}

TEST_F(PostRender, ColorCorrectionMatchesTheAnalyticCurvesWithinTheLutsBound) {
  Rig rig(context(), 160, 90);
  PostProcess post;
  post.color.enabled = true;
  post.color.near_grade.shadows = {0.05f, 0.0f, 0.08f};
  post.color.near_grade.midtones = {1.2f, 1.0f, 0.85f};
  post.color.near_grade.highlights = {1.05f, 0.95f, 0.85f};
  post.color.near_grade.contrast = 1.2f;
  post.color.near_grade.brightness = 0.02f;
  post.color.far_grade = post.color.near_grade;
  FrameStats stats;
  HostImage rt0;
  const HostImage out = rig.render(post, &stats, &rt0);
  EXPECT_TRUE(stats.pass("post_lut")->recorded);
  const Difference d = compare_to_expected(out, rt0, post);
  // The 32^3 LUT's own worst error is 1.97/255 for a stronger grade (post_lut_test), the
  // device's filtering and the output's rounding add to it (measured: worst 2/255, mean 0.09).
  EXPECT_LE(d.worst, 3);
  EXPECT_LT(d.mean, 0.6);
  std::printf("graded output against the analytic curves: worst %d/255, mean %.3f/255\n", d.worst, d.mean);
}

TEST_F(PostRender, TheNearAndFarGradesBlendLinearlyWithViewDepth) {
  Rig rig(context(), 160, 90);
  PostProcess post;
  post.color.enabled = true;
  post.color.near_grade.brightness = -1.0f;  // everything black up to near_depth
  post.color.far_grade.brightness = 1.0f;    // everything white from far_depth
  post.color.near_depth = 4.0f;
  post.color.far_depth = 12.0f;
  FrameDescription f = rig.scene.frame;
  f.post = post;
  bake_color_luts(f.post.color);
  Capture c;
  c.output = c.depth = true;
  const FrameResult r = rig.renderer.finish(rig.renderer.submit(f, *rig.gpu, c));
  const glm::mat4 inv_proj = glm::inverse(f.view.proj);
  int worst = 0;
  std::size_t near = 0, far = 0, between = 0;
  for (uint32_t y = 0; y < r.output.height; ++y)
    for (uint32_t x = 0; x < r.output.width; ++x) {
      const std::size_t p = std::size_t(y) * r.output.width + x;
      const float d = r.depth[p];
      float t = 1.0f;  // the background counts as far
      if (d < 1.0f) {
        const glm::vec2 uv((float(x) + 0.5f) / float(r.output.width), (float(y) + 0.5f) / float(r.output.height));
        const float z = -encoding::view_position_from_depth(inv_proj, uv, encoding::world_depth_from_stored(d)).z;
        t = std::clamp((z - 4.0f) / 8.0f, 0.0f, 1.0f);
      }
      near += t == 0.0f;
      far += t == 1.0f;
      between += t > 0.0f && t < 1.0f;
      // Display value t (sRGB-encoded); the depth is D24, its view depth good to millimetres.
      worst = std::max(worst, std::abs(channel(r.output, p, 1) - int(std::lround(t * 255.0f))));
    }
  EXPECT_GT(near, 100u);
  EXPECT_GT(far, 100u);
  EXPECT_GT(between, 100u);
  EXPECT_LE(worst, 2);
}

TEST_F(PostRender, BloomSpreadsOnlyWhatIsAboveTheThresholdAndEachLevelIsATimedPass) {
  Rig rig(context(), 160, 90);
  PostProcess base;
  base.tone = ToneCurve::reinhard;
  PostProcess bloom = base;
  bloom.bloom.enabled = true;
  bloom.bloom.threshold = 1.0f;
  bloom.bloom.intensity = 1.0f;
  bloom.bloom.levels = 5;
  FrameStats stats;
  const HostImage plain = rig.render(base);
  const HostImage bloomed = rig.render(bloom, &stats);
  for (uint32_t i = 1; i <= 5; ++i) {
    const PassStats* down = stats.pass("bloom_down_" + std::to_string(i));
    ASSERT_NE(down, nullptr) << i;
    EXPECT_TRUE(down->recorded);
    if (context().info().timestamps) {
      EXPECT_TRUE(down->timed) << i;
    }
    if (i < 5) {
      ASSERT_NE(stats.pass("bloom_up_" + std::to_string(i)), nullptr) << i;
    }
  }
  EXPECT_EQ(stats.pass("bloom_down_6"), nullptr);
  // Bloom only adds light: nothing darker, and a halo around the glowing box.
  std::size_t brighter = 0;
  for (std::size_t p = 0; p < std::size_t(plain.width) * plain.height; ++p) {
    for (int c = 0; c < 3; ++c) ASSERT_GE(channel(bloomed, p, c), channel(plain, p, c)) << p;
    brighter += channel(bloomed, p, 0) > channel(plain, p, 0) + 4;
  }
  EXPECT_GT(brighter, 200u);
  // Nothing above the threshold: bloom adds exact zeros, the image is the one without it.
  bloom.bloom.threshold = 100.0f;
  bloom.bloom.knee = 0.5f;
  const HostImage none = rig.render(bloom);
  EXPECT_EQ(none.pixels, plain.pixels);
}

TEST_F(PostRender, GrainDependsOnlyOnTheFrameIndex) {
  Rig rig(context(), 160, 90);
  PostProcess post;
  post.grain.enabled = true;
  post.grain.intensity = 0.08f;
  post.frame_index = 41;
  const HostImage a = rig.render(post);
  const HostImage again = rig.render(post);
  post.frame_index = 42;
  const HostImage next = rig.render(post);
  EXPECT_EQ(a.pixels, again.pixels);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) differ += a.pixels[i] != next.pixels[i];
  EXPECT_GT(differ, a.pixels.size() / 4);
  // Another renderer (one frame in flight, another slot order) draws frame 42 the same.
  Rig other(context(), 160, 90, 1);
  EXPECT_EQ(other.render(post).pixels, next.pixels);
}

// Frames built by extraction: the frame index and the LUTs come from FrameExtractor, the LUTs
// baked by its job; one and two workers give the same frames and so the same images.
TEST_F(PostRender, GrainAndGradedFramesFromExtractionAreIdenticalForOneAndTwoWorkers) {
  auto images = [&](uint32_t workers) {
    ecs::Registry registry;
    gameplay::PostProcessComponent pc;
    pc.post.grain.enabled = true;
    pc.post.color.enabled = true;
    pc.post.color.near_grade.shadows = glm::vec3(0.1f, 0.0f, 0.2f);
    pc.post.color.far_grade.highlights = glm::vec3(0.8f, 0.9f, 1.0f);
    registry.emplace<gameplay::PostProcessComponent>(registry.create(), pc);
    jobs::SchedulerConfig config;
    config.threads = workers;
    jobs::JobScheduler scheduler(config);
    gameplay::FrameExtractor extractor;
    gameplay::CameraView camera;
    camera.world = glm::dmat4(1.0);
    camera.aspect = 160.0f / 90.0f;
    Rig rig(context(), 160, 90);
    std::vector<HostImage> out;
    for (int i = 0; i < 3; ++i) {
      FrameDescription f;
      gameplay::ExtractionStats stats;
      EXPECT_TRUE(scheduler.run_main([&] { extractor.extract(scheduler, registry, {}, camera, f, stats); }).ok());
      EXPECT_EQ(f.post.frame_index, uint64_t(i));
      f.background = glm::vec3(0.2f);
      Capture c;
      c.output = true;
      out.push_back(rig.renderer.finish(rig.renderer.submit(f, *rig.gpu, c)).output);
    }
    return out;
  };
  const std::vector<HostImage> one = images(1), two = images(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i].pixels, two[i].pixels) << "frame " << i;
  EXPECT_NE(one[0].pixels, one[1].pixels);  // the grain moves from frame to frame
}

TEST_F(PostRender, EachFrameInFlightAppliesItsOwnLuts) {
  Rig rig(context(), 96, 54, 2);
  auto graded = [](float brightness, uint32_t size) {
    PostProcess p;
    p.color.enabled = true;
    p.color.near_grade.brightness = p.color.far_grade.brightness = brightness;
    p.color.lut_size = size;
    return p;
  };
  const PostProcess grades[] = {graded(0.2f, 32), graded(-0.2f, 16), graded(0.1f, 32)};
  std::vector<HostImage> alone;
  for (const PostProcess& g : grades) alone.push_back(rig.render(g));
  // The three submitted before any is finished: the second reuses no slot of the first.
  std::vector<FrameTicket> tickets;
  std::vector<HostImage> pipelined;
  for (const PostProcess& g : grades) {
    FrameDescription f = rig.scene.frame;
    f.post = g;
    bake_color_luts(f.post.color);
    Capture c;
    c.output = true;
    tickets.push_back(rig.renderer.submit(f, *rig.gpu, c));
  }
  for (FrameTicket t : tickets) pipelined.push_back(rig.renderer.finish(t).output);
  for (std::size_t i = 0; i < alone.size(); ++i) EXPECT_EQ(pipelined[i].pixels, alone[i].pixels) << i;
  EXPECT_NE(alone[0].pixels, alone[1].pixels);
}

TEST_F(PostRender, AFrameWhoseLutsWereNotBakedIsRefusedSayingSo) {
  Rig rig(context(), 64, 36);
  FrameDescription f = rig.scene.frame;
  f.post.color.enabled = true;
  try {
    rig.renderer.render(f, *rig.gpu);
    FAIL() << "rendered a frame without LUTs";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bake_color_luts"), std::string::npos) << e.what();
  }
  f.post.color.enabled = false;
  f.post.exposure = -1.0f;
  EXPECT_THROW(rig.renderer.render(f, *rig.gpu), Error);
}

TEST_F(PostRender, QualityKnobsOutOfRangeAreRefusedNamingTheSettingAndTheNextFrameRenders) {
  Rig rig(context(), 64, 36);
  FrameDescription f = rig.scene.frame;
  f.post.dof.enabled = true;
  for (auto [knob, bad] : {std::pair<uint32_t RendererSettings::*, uint32_t>{&RendererSettings::motion_blur_samples, 0u},
                           {&RendererSettings::motion_blur_samples, 65u},
                           {&RendererSettings::dof_taps, 0u},
                           {&RendererSettings::dof_taps, 129u}}) {
    rig.renderer.settings() = RendererSettings{};
    rig.renderer.settings().*knob = bad;
    const std::string name = knob == &RendererSettings::dof_taps ? "dof_taps" : "motion_blur_samples";
    try {
      rig.renderer.render(f, *rig.gpu);
      ADD_FAILURE() << "rendered with " << name << " " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name + " is " + std::to_string(bad)), std::string::npos) << e.what();
    }
  }
  rig.renderer.settings() = RendererSettings{};
  EXPECT_NO_THROW(rig.renderer.render(f, *rig.gpu));
}

TEST_F(PostRender, TheReferenceModesFloatRangeIsToneMappedBeyondTwo) {
  Rig rig(context(), 160, 90, 2, GBufferPrecision::reference);
  rig.scene.frame.lights[0].intensity = 12.0f;  // light far above the talk's [0..2]
  PostProcess clamp;
  clamp.exposure = 1.0001f;
  PostProcess aces;
  aces.tone = ToneCurve::aces;
  aces.exposure = 0.6f;
  HostImage rt0;
  const HostImage clamped = rig.render(clamp, nullptr, &rt0);
  const HostImage mapped = rig.render(aces);
  ASSERT_EQ(rt0.type, PixelType::f16);
  std::size_t above_two = 0, saturated = 0, kept = 0;
  for (std::size_t p = 0; p < std::size_t(rt0.width) * rt0.height; ++p) {
    uint16_t half = 0;
    std::memcpy(&half, &rt0.pixels[p * 8], sizeof half);
    const float r = glm::unpackHalf1x16(half);
    if (r < 2.5f || r > 10.0f) continue;
    ++above_two;
    saturated += channel(clamped, p, 0) == 255;
    kept += channel(mapped, p, 0) < 255;
  }
  EXPECT_GT(above_two, 50u);
  EXPECT_EQ(saturated, above_two);
  EXPECT_EQ(kept, above_two);
}

TEST_F(PostRender, LensReflectionsAddGhostsOfBrightPixelsAndNothingWithoutThem) {
  Rig rig(context(), 160, 90);
  PostProcess base;
  base.tone = ToneCurve::reinhard;
  PostProcess lens = base;
  lens.lens.enabled = true;
  lens.lens.intensity = 2.0f;
  lens.lens.halo_intensity = 0.5f;
  FrameStats stats;
  const HostImage plain = rig.render(base);
  const HostImage ghosts = rig.render(lens, &stats);
  // The bloom's passes run for the reflections (bloom itself stays off: no halo round the box).
  EXPECT_TRUE(stats.pass("bloom_down_1")->recorded);
  std::size_t brighter = 0;
  for (std::size_t p = 0; p < std::size_t(plain.width) * plain.height; ++p) {
    for (int c = 0; c < 3; ++c) ASSERT_GE(channel(ghosts, p, c), channel(plain, p, c)) << p;
    brighter += channel(ghosts, p, 2) > channel(plain, p, 2) + 2;
  }
  EXPECT_GT(brighter, 50u);
  // Nothing above the threshold: the reflections add exact zeros.
  lens.bloom.threshold = 100.0f;
  EXPECT_EQ(rig.render(lens).pixels, plain.pixels);
}

// Goldens, one per effect at fixed settings (320x180).
TEST_F(PostGolden, ToneMappedSceneMatchesGolden) {
  Rig rig(context(), 320, 180);
  PostProcess post;
  post.exposure = 1.3f;
  post.tone = ToneCurve::aces;
  const testing::CompareReport r = testing::check_golden("post_tone_aces", rig.render(post));
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(PostGolden, BloomedSceneMatchesGolden) {
  Rig rig(context(), 320, 180);
  PostProcess post;
  post.tone = ToneCurve::reinhard;
  post.bloom.enabled = true;
  post.bloom.threshold = 0.9f;
  post.bloom.intensity = 0.8f;
  const testing::CompareReport r = testing::check_golden("post_bloom", rig.render(post));
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(PostGolden, DepthGradedSceneMatchesGolden) {
  Rig rig(context(), 320, 180);
  PostProcess post;
  post.tone = ToneCurve::reinhard;
  post.color.enabled = true;
  post.color.near_grade.shadows = {0.04f, 0.02f, 0.0f};
  post.color.near_grade.highlights = {1.1f, 1.0f, 0.85f};
  post.color.near_grade.contrast = 1.15f;
  post.color.far_grade.shadows = {0.0f, 0.03f, 0.08f};
  post.color.far_grade.midtones = {0.85f, 0.95f, 1.15f};
  post.color.far_grade.brightness = 0.05f;
  post.color.near_depth = 3.0f;
  post.color.far_depth = 20.0f;
  const testing::CompareReport r = testing::check_golden("post_graded", rig.render(post));
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(PostGolden, FilmGrainOfFrameSevenMatchesGolden) {
  Rig rig(context(), 320, 180);
  PostProcess post;
  post.grain.enabled = true;
  post.grain.intensity = 0.06f;
  post.frame_index = 7;
  const testing::CompareReport r = testing::check_golden("post_grain", rig.render(post));
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(PostGolden, LensReflectionsOfTheGlowingBoxMatchGolden) {
  Rig rig(context(), 320, 180);
  PostProcess post;
  post.tone = ToneCurve::reinhard;
  post.bloom.enabled = true;
  post.bloom.intensity = 0.3f;
  post.lens.enabled = true;
  post.lens.intensity = 1.5f;
  post.lens.halo_intensity = 0.4f;
  const testing::CompareReport r = testing::check_golden("post_lens", rig.render(post));
  EXPECT_TRUE(r.passed) << r.message;
}

}  // namespace
}  // namespace halogen::render
