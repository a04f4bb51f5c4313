// MSAA in the deferred path (issue 24, docs/plans/msaa.md steps 2 and 3): RendererDesc::samples,
// the multisampled G-buffer, every pass drawing into it at that count, the lighting shaders'
// per-sample variants, and the resolves the output, post-processing and readbacks read.
// ctest label `msaa`; every 4x test skips on a device without 4x.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/render/decal_set.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/error.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/image_compare.h"
#include "halogen/render/image_error.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/render/srgb.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using MsaaDeferred = testing::VulkanTest;

bool has_4x(const Context& ctx) { return (ctx.info().sample_counts & VK_SAMPLE_COUNT_4_BIT) != 0; }

RendererDesc desc_of(uint32_t w, uint32_t h, uint32_t samples) {
  RendererDesc d;
  d.width = w;
  d.height = h;
  d.samples = samples;
  return d;
}

struct Fixture {
  PipelineCache cache;
  DeferredRenderer renderer;
  Fixture(const Context& ctx, uint32_t w, uint32_t h, uint32_t samples)
      : cache(ctx, ""), renderer(ctx, cache, desc_of(w, h, samples)) {}
};

bool ran(const FrameStats& stats, const char* pass) {
  const PassStats* p = stats.pass(pass);
  return p && p->recorded;
}

// The Cornell box under a point light, a spot light and the sun (lights_test.cpp's frame).
struct CornellFrame {
  SceneAsset asset = load_gltf(asset_path("gltf/CornellBox/CornellBox.glb"));
  FrameDescription frame(const GpuScene& scene, float aspect) const {
    const Bounds b = asset.world_bounds();
    FrameDescription f;
    f.view = frame_bounds(b.min, b.max, {0.0f, 0.0f, 1.0f}, 0.8f, aspect);
    scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    const float size = glm::length(b.max - b.min);
    LocalLight point;
    point.position = centre + glm::vec3(0.0f, 0.25f, 0.0f) * size;
    point.radius = 0.8f * size;
    point.color = {1.0f, 0.9f, 0.75f};
    point.intensity = 1.2f;
    f.lights.push_back(point);
    LocalLight spot = point;
    spot.type = LocalLightType::spot;
    spot.position = centre + glm::vec3(-0.2f, 0.1f, 0.35f) * size;
    spot.radius = 0.9f * size;
    spot.color = {0.4f, 0.7f, 1.0f};
    spot.intensity = 1.5f;
    spot.direction = glm::normalize(glm::vec3(0.5f, -0.6f, -1.0f));
    spot.outer_angle = 0.3f;
    spot.inner_angle = 0.2f;
    f.lights.push_back(spot);
    f.suns.push_back({glm::normalize(glm::vec3(0.2f, -0.3f, -1.0f)), glm::vec3(1.0f, 0.8f, 0.6f), 0.3f});
    f.ambient = glm::vec3(0.03f);
    return f;
  }
  // The same with the spot light casting a shadow (the whole box its casters).
  FrameDescription shadowed_frame(const GpuScene& scene, float aspect) const {
    FrameDescription f = frame(scene, aspect);
    LocalLight& spot = f.lights[1];
    spot.cast_shadows = true;
    spot.shadow_list = 0;
    spot.shadow_strength = 1.0f;
    ShadowList list;
    list.view_proj[0] = spot_shadow_view_proj(spot);
    list.parts = f.opaque;
    f.shadow_lists.push_back(list);
    return f;
  }
};

TEST_F(MsaaDeferred, ASampleCountTheDeviceLacksIsRefusedNamingTheCountsItHas) {
  const Context& ctx = context();
  PipelineCache cache(ctx, "");
  for (uint32_t samples : {0u, 3u, 2u, 8u, 16u, 64u}) {
    if (ctx.info().sample_counts & samples) continue;  // a count this device has
    try {
      DeferredRenderer renderer(ctx, cache, desc_of(64, 64, samples));
      ADD_FAILURE() << samples << " samples were accepted";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(std::to_string(samples) + " samples"), std::string::npos) << message;
      EXPECT_NE(message.find("renders " + sample_count_list(ctx.info().sample_counts)), std::string::npos) << message;
    }
  }
}

// MSAA's default from measurement (the sandbox's --msaa auto): the largest count whose
// measured frame fits the budget, counts past a miss not taken, one sample when even one
// sample's frame misses (lavapipe's case: nothing to spend on more).
TEST(MsaaDefault, TheLargestCountWhoseFrameFitsTheBudgetIsChosen) {
  EXPECT_EQ(pick_sample_count({{1, 5.0}, {2, 8.0}, {4, 12.0}, {8, 40.0}}, 33.0), 4u);
  EXPECT_EQ(pick_sample_count({{1, 5.0}, {4, 30.0}}, 33.0), 4u);
  EXPECT_EQ(pick_sample_count({{1, 5.0}, {2, 40.0}, {4, 20.0}}, 33.0), 1u) << "a miss ends the choice";
  EXPECT_EQ(pick_sample_count({{1, 120.0}}, 33.0), 1u);
  EXPECT_EQ(pick_sample_count({{1, 120.0}, {4, 20.0}}, 33.0), 1u);
  EXPECT_EQ(pick_sample_count({}, 33.0), 1u);
  EXPECT_EQ(pick_sample_count({{1, 5.0}, {4, std::numeric_limits<double>::quiet_NaN()}}, 33.0), 1u);
}

// A grey box (albedo 0.5) turned about two axes, so that no edge runs along a pixel row or
// column, seen from 3 m in front: the silhouette and resolve tests' frame, unlit but for
// `ambient` on `background`.
struct TurnedBox {
  SceneAsset asset;
  TurnedBox() {
    MaterialAsset grey;
    grey.base_color = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    add_box(asset, glm::vec3(0.6f), glm::rotate(glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0, 1, 0)), 0.35f, glm::vec3(1, 0, 0)),
            add_material(asset, grey));
  }
  FrameDescription frame(const GpuScene& scene, float aspect, glm::vec3 background, glm::vec3 ambient) const {
    FrameDescription f;
    f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0))), 0.9f, aspect, 0.1f, 20.0f);
    scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
    f.background = background;
    f.ambient = ambient;
    return f;
  }
};

// A dark box in front of a white background, unlit: at 1x every pixel is the box's or the
// background's; at 4x the pixels its silhouette crosses take the covered share of samples (the
// mean of 1, 2 or 3 of 4 in linear light), and only those.
TEST_F(MsaaDeferred, ASilhouetteBlendsItsTwoSidesAt4xAndNotAt1x) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 96, kH = 64;
  const TurnedBox box;
  auto render = [&](uint32_t samples, FrameStats& stats) {
    Fixture fx(context(), kW, kH, samples);
    const auto scene = fx.renderer.upload(box.asset);
    // The box black (no light), the background white.
    stats = fx.renderer.render(box.frame(*scene, float(kW) / float(kH), glm::vec3(1.0f), glm::vec3(0.0f)), *scene);
    return fx.renderer.read_output();
  };
  FrameStats one_stats, four_stats;
  const HostImage one = render(1, one_stats), four = render(4, four_stats);
  auto red = [](const HostImage& img, int x, int y) {
    return std::to_integer<int>(img.pixels[(std::size_t(y) * img.width + x) * 4]);
  };
  // The 1x image's silhouette: a pixel with a 4-neighbour of the other side.
  auto on_edge = [&](int x, int y) {
    const bool box = red(one, x, y) < 128;
    for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = std::clamp(x + dx, 0, int(kW) - 1), ny = std::clamp(y + dy, 0, int(kH) - 1);
      if ((red(one, nx, ny) < 128) != box) return true;
    }
    return false;
  };
  int partial_one = 0, partial_four = 0, edge_pixels = 0, box_pixels = 0;
  for (int y = 0; y < int(kH); ++y)
    for (int x = 0; x < int(kW); ++x) {
      const int r1 = red(one, x, y), r4 = red(four, x, y);
      partial_one += (r1 != 0 && r1 != 255) ? 1 : 0;
      box_pixels += r1 == 0 ? 1 : 0;
      edge_pixels += on_edge(x, y) ? 1 : 0;
      if (r4 == 0 || r4 == 255) {
        if (!on_edge(x, y)) {
          EXPECT_EQ(r4, r1) << "away from the silhouette 4x is 1x, at " << x << ", " << y;
        }
        continue;
      }
      ++partial_four;
      EXPECT_TRUE(on_edge(x, y)) << "a blended pixel off the silhouette at " << x << ", " << y;
      // 1, 2 or 3 of 4 samples white: linear 0.25, 0.5, 0.75 -> sRGB 137, 188, 225.
      const int nearest = std::min({std::abs(r4 - 137), std::abs(r4 - 188), std::abs(r4 - 225)});
      EXPECT_LE(nearest, 1) << "value " << r4 << " at " << x << ", " << y;
    }
  EXPECT_EQ(partial_one, 0);
  EXPECT_GT(box_pixels, 500);
  EXPECT_GT(partial_four, edge_pixels / 4) << "most silhouette pixels are partly covered";
  EXPECT_EQ(one_stats.msaa_samples, 1u);
  EXPECT_EQ(four_stats.msaa_samples, 4u);
  EXPECT_EQ(one_stats.pass("gbuffer_resolve"), nullptr) << "no resolve pass at one sample";
  EXPECT_EQ(one_stats.pass("accumulation_resolve"), nullptr);
  EXPECT_TRUE(ran(four_stats, "gbuffer_resolve"));
  EXPECT_TRUE(ran(four_stats, "accumulation_resolve"));
}

// Resolving after the tone map (RendererSettings::msaa_resolve_after_tone_map): a box lit
// twice as bright as white (ambient 4 on albedo 0.5, RT0's whole range) on black. Each sample is
// clamped or tone mapped first, then averaged, so a silhouette pixel is the covered share of
// the box's display value: 1, 2 or 3 quarters. Resolved before, the linear mean saturates:
// half covered is already white, and the edge is as aliased as at one sample. Both through the
// output pass (the clamp) and the post pass (Reinhard).
TEST_F(MsaaDeferred, ResolvingAfterTheToneMapKeepsABrightEdgesCoverage) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 96, kH = 64;
  const TurnedBox box;
  Fixture fx(context(), kW, kH, 4);
  const auto scene = fx.renderer.upload(box.asset);
  FrameDescription f = box.frame(*scene, float(kW) / float(kH), glm::vec3(0.0f), glm::vec3(4.0f));
  for (const bool post : {false, true}) {
    SCOPED_TRACE(post ? "post pass, Reinhard" : "output pass, clamp");
    f.post.tone = post ? ToneCurve::reinhard : ToneCurve::clamp;
    HostImage image[2];
    FrameStats stats[2];
    for (int after = 0; after < 2; ++after) {
      fx.renderer.settings().msaa_resolve_after_tone_map = after == 1;
      stats[after] = fx.renderer.render(f, *scene);
      image[after] = fx.renderer.read_output();
      EXPECT_EQ(ran(stats[after], "post"), post);
    }
    auto linear = [](const HostImage& img, std::size_t i) { return double(srgb8_to_linear(std::to_integer<uint8_t>(img.pixels[i * 4]))); };
    // The box's display value: the brightest pixel (fully covered).
    double box = 0.0;
    for (std::size_t i = 0; i < std::size_t(kW) * kH; ++i) box = std::max(box, linear(image[1], i));
    ASSERT_GT(box, 0.5);
    int partial = 0, off_quarter = 0;
    double sum[2] = {};
    for (std::size_t i = 0; i < std::size_t(kW) * kH; ++i) {
      const double a = linear(image[1], i) / box;
      if (a < 0.01 || a > 0.99) continue;  // background or box
      ++partial;
      sum[0] += linear(image[0], i) / box;
      sum[1] += a;
      const double nearest = std::min({std::abs(a - 0.25), std::abs(a - 0.5), std::abs(a - 0.75)});
      off_quarter += nearest > 0.02 ? 1 : 0;
    }
    std::printf("%s: %d silhouette pixels, their mean share of the box %.3f resolved after the tone map, %.3f before\n",
                post ? "post (Reinhard)" : "output (clamp)", partial, sum[1] / partial, sum[0] / partial);
    EXPECT_GT(partial, 40);
    EXPECT_EQ(off_quarter, 0) << "after the tone map a silhouette pixel is 1, 2 or 3 quarters of the box";
    EXPECT_GT(sum[0] / partial, sum[1] / partial + 0.1) << "before, the bright side saturates the edge";
  }
}

// The same lit frame at 1x, at 4x and supersampled (1x at four times the width and height, each
// 4x4 block averaged in linear light): 4x lands much nearer the supersampled image than 1x does.
// (Against 2x2 supersampling, as many samples as 4x in an ordered grid, the two measured the
// same mean FLIP, 0.0154 and 0.0155: a different pattern of four, not a better estimate.) The
// per-light queries count samples; as pixels they match 1x's.
TEST_F(MsaaDeferred, FourSamplesAreCloserToTheSupersampledReferenceThanOne) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 192, kH = 108;
  const CornellFrame cornell;
  auto render = [&](uint32_t w, uint32_t h, uint32_t samples, FrameStats& stats) {
    Fixture fx(context(), w, h, samples);
    const auto scene = fx.renderer.upload(cornell.asset);
    stats = fx.renderer.render(cornell.frame(*scene, float(w) / float(h)), *scene);
    return fx.renderer.read_output();
  };
  FrameStats s1, s4, ss;
  const HostImage one = render(kW, kH, 1, s1), four = render(kW, kH, 4, s4);
  const HostImage reference = downsample_box(render(4 * kW, 4 * kH, 1, ss), 4);
  const double e1 = flip(reference, one).mean, e4 = flip(reference, four).mean;
  std::printf("mean FLIP against the 4x4 supersampled frame: 1x %.4f, 4x %.4f\n", e1, e4);
  EXPECT_GT(s4.msaa_edge_pixels, 0u);
  EXPECT_LT(e4, 0.6 * e1);
  ASSERT_EQ(s4.lights.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(s4.lights[i].lit_pixels, s4.lights[i].lit_samples / 4);
    EXPECT_EQ(s1.lights[i].lit_pixels, s1.lights[i].lit_samples);
    EXPECT_NEAR(double(s4.lights[i].lit_pixels), double(s1.lights[i].lit_pixels), 0.03 * double(s1.lights[i].lit_pixels))
        << "light " << i;
  }
  EXPECT_TRUE(s4.sun_stencil);
  EXPECT_NEAR(double(s4.sun_marked_pixels), double(s1.sun_marked_pixels), 0.03 * double(s1.sun_marked_pixels));
}

// The readbacks at 4x are the resolves: 1x images of the renderer's size, RT1-3 and depth
// sample 0, RT0 the mean. Sample 0 of the standard 4x pattern lies at (0.375, 0.125) in its
// pixel: the depth read back equals a 1x render whose projection moves the scene by the other
// (0.125, 0.375) of a pixel, so that each pixel centre lands where sample 0 was. The normals
// are the geometry pass's, shaded once per pixel at its centre: 1x's unmoved normals.
TEST_F(MsaaDeferred, TheReadbacksAreTheOneSampleResolves) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 128, kH = 72;
  const CornellFrame cornell;
  auto render = [&](uint32_t samples, bool moved, std::vector<float>& depth, HostImage& normals) {
    Fixture fx(context(), kW, kH, samples);
    const auto scene = fx.renderer.upload(cornell.asset);
    FrameDescription f = cornell.frame(*scene, float(kW) / float(kH));
    if (moved)
      f.view.proj = glm::translate(glm::mat4(1.0f), glm::vec3(2.0f * 0.125f / kW, 2.0f * 0.375f / kH, 0.0f)) * f.view.proj;
    fx.renderer.render(f, *scene);
    depth = fx.renderer.read_depth();
    normals = fx.renderer.read_gbuffer(1);
    const HostImage rt0 = fx.renderer.read_gbuffer(0);
    EXPECT_EQ(rt0.width, kW);
    EXPECT_EQ(rt0.height, kH);
  };
  std::vector<float> depth4, depth_moved, depth1;
  HostImage normals4, normals_moved, normals1;
  render(4, false, depth4, normals4);
  render(1, true, depth_moved, normals_moved);
  render(1, false, depth1, normals1);
  ASSERT_EQ(depth4.size(), std::size_t(kW) * kH);
  ASSERT_EQ(normals4.pixels.size(), normals1.pixels.size());
  std::size_t equal_moved = 0, equal_unmoved = 0, same_normal = 0, background = 0;
  for (std::size_t i = 0; i < depth4.size(); ++i) {
    equal_moved += std::abs(depth4[i] - depth_moved[i]) <= 1e-6f ? 1 : 0;
    equal_unmoved += std::abs(depth4[i] - depth1[i]) <= 1e-6f ? 1 : 0;
    background += depth1[i] >= 1.0f ? 1 : 0;
    same_normal += std::equal(normals1.pixels.begin() + 4 * i, normals1.pixels.begin() + 4 * i + 4,
                              normals4.pixels.begin() + 4 * i)
                       ? 1
                       : 0;
  }
  std::printf("depth equal to the moved 1x render %zu, to the unmoved %zu (background %zu); normals equal %zu of %zu\n",
              equal_moved, equal_unmoved, background, same_normal, depth4.size());
  EXPECT_GT(equal_moved, depth4.size() * 99 / 100);
  EXPECT_LT(equal_unmoved, background + (depth4.size() - background) / 2) << "sample 0 is not the pixel centre";
  EXPECT_GT(same_normal, depth4.size() * 95 / 100);
}

// Every lighting method draws at 4x, the reference precision too, with three frames in flight
// and a resize between frames; the tiled method (RT0 a multisampled storage image) agrees with
// the volumes under each way of lighting the samples, or is refused on a device without
// multisampled storage images, naming the feature.
TEST_F(MsaaDeferred, TheLightingMethodsThePrecisionsAndAResizeRenderAt4x) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 96, kH = 54;
  const CornellFrame cornell;
  Fixture volumes(context(), kW, kH, 4);
  const auto scene = volumes.renderer.upload(cornell.asset);
  volumes.renderer.settings().lighting = LightingMethod::stencil_volumes;
  const FrameDescription f = cornell.frame(*scene, float(kW) / float(kH));
  volumes.renderer.render(f, *scene);
  const HostImage reference = volumes.renderer.read_output();
  for (LightingMethod m : {LightingMethod::adaptive, LightingMethod::full_screen, LightingMethod::forward_single_pass,
                           LightingMethod::forward_multi_pass}) {
    volumes.renderer.settings().lighting = m;
    const FrameStats stats = volumes.renderer.render(f, *scene);
    EXPECT_EQ(stats.lights_tiled, 0u) << lighting_method_name(m);
    const double e = flip(reference, volumes.renderer.read_output()).mean;
    EXPECT_LT(e, 0.05) << lighting_method_name(m) << " against stencil volumes, both at 4x";
  }
  volumes.renderer.settings().lighting = LightingMethod::tiled;
  if (context().info().storage_image_multisample) {  // RT0 a multisampled storage image
    for (int scheme = 0; scheme < int(MsaaLighting::count); ++scheme) {
      const MsaaLighting m = MsaaLighting(scheme);
      if (m == MsaaLighting::talk && !context().info().post_depth_coverage) continue;
      volumes.renderer.settings().msaa_lighting = m;
      volumes.renderer.settings().lighting = LightingMethod::stencil_volumes;
      volumes.renderer.render(f, *scene);
      const HostImage by_volumes = volumes.renderer.read_output();
      volumes.renderer.settings().lighting = LightingMethod::tiled;
      const FrameStats stats = volumes.renderer.render(f, *scene);
      EXPECT_EQ(stats.lights_tiled, 2u);
      const double e = flip(by_volumes, volumes.renderer.read_output()).mean;
      std::printf("tiled against stencil volumes at 4x, %s: mean FLIP %.5f\n", msaa_lighting_name(m), e);
      EXPECT_LT(e, 0.02) << msaa_lighting_name(m);  // lighting_methods_test's bound at one sample
    }
    volumes.renderer.settings().msaa_lighting = MsaaLighting::edges;
  } else {
    try {
      volumes.renderer.render(f, *scene);
      ADD_FAILURE() << "the tiled method rendered at 4x without multisampled storage images";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("shaderStorageImageMultisample"), std::string::npos) << e.what();
    }
  }
  volumes.renderer.settings().lighting = LightingMethod::stencil_volumes;
  volumes.renderer.resize(2 * kW, 2 * kH);
  const FrameDescription wide = cornell.frame(*scene, float(kW) / float(kH));
  for (int i = 0; i < 2; ++i) volumes.renderer.render(wide, *scene);
  EXPECT_EQ(volumes.renderer.read_output().width, 2 * kW);

  PipelineCache cache(context(), "");
  RendererDesc d = desc_of(kW, kH, 4);
  d.precision = GBufferPrecision::reference;
  d.frames_in_flight = 3;
  DeferredRenderer reference_mode(context(), cache, d);
  const auto ref_scene = reference_mode.upload(cornell.asset);
  const FrameDescription rf = cornell.frame(*ref_scene, float(kW) / float(kH));
  std::vector<FrameTicket> tickets;
  for (int i = 0; i < 4; ++i) tickets.push_back(reference_mode.submit(rf, *ref_scene));
  for (FrameTicket t : tickets) EXPECT_EQ(reference_mode.finish(t).stats.msaa_samples, 4u);
  EXPECT_LT(flip(reference, reference_mode.read_output()).mean, 0.05) << "the reference precision at 4x";
  if (!context().info().storage_image_multisample) return;
  // The tiled method there too (RT0 RGBA16F, multisampled storage), frames in flight, and after
  // a resize (its set rewritten for the new targets).
  reference_mode.settings().lighting = LightingMethod::tiled;
  tickets.clear();
  for (int i = 0; i < 4; ++i) tickets.push_back(reference_mode.submit(rf, *ref_scene));
  for (FrameTicket t : tickets) EXPECT_EQ(reference_mode.finish(t).stats.lights_tiled, 2u);
  EXPECT_LT(flip(reference, reference_mode.read_output()).mean, 0.05) << "tiled in the reference precision at 4x";
  reference_mode.resize(2 * kW, 2 * kH);
  const FrameDescription wide_ref = cornell.frame(*ref_scene, float(kW) / float(kH));
  EXPECT_EQ(reference_mode.render(wide_ref, *ref_scene).lights_tiled, 2u);
  EXPECT_EQ(reference_mode.read_output().width, 2 * kW);
}

// A wall filling the view, and optionally a box standing in front of it, inside a light whose
// volume holds the camera (shaded over every pixel: one draw, no stencil mark).
struct WallFrame {
  static constexpr uint32_t kW = 96, kH = 64;
  SceneAsset asset;
  explicit WallFrame(bool box) {
    MaterialAsset m;
    m.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    const uint32_t material = add_material(asset, m);
    add_box(asset, glm::vec3(20.0f, 20.0f, 0.1f), glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -2.0f)), material);
    if (box)
      add_box(asset, glm::vec3(0.5f),
              glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -1.0f)), 0.6f, glm::vec3(0.3f, 1, 0.2f)),
              material);
  }
  FrameDescription frame(const GpuScene& scene) const {
    FrameDescription f;
    f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0, 0, 1.5f), glm::vec3(0, 0, -2.0f), glm::vec3(0, 1, 0))), 0.9f,
                       float(kW) / float(kH), 0.1f, 20.0f);
    scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
    LocalLight l;
    l.position = glm::vec3(0.3f, 0.4f, 1.0f);
    l.radius = 8.0f;  // the camera inside, the whole visible wall within reach
    l.color = glm::vec3(1.0f, 0.9f, 0.8f);
    l.intensity = 1.5f;
    f.lights.push_back(l);
    f.ambient = glm::vec3(0.05f);
    return f;
  }
};

// The talk's point: a pixel whose samples agree is lit once, an edge pixel per sample. On the flat
// wall no pixel is an edge and every pixel the light reached it shaded once; with the box the
// edge pass marks its silhouette and creases, and the light shaded exactly those per sample
// (an occlusion query around its per-sample draw), the rest once. The once-per-pixel pipeline's
// shader reads no sample index, so by Vulkan's rule it runs once per pixel (llvmpipe's fragment
// invocation counter counts 4x4 blocks per sample, so it cannot show this).
TEST_F(MsaaDeferred, AFlatWallIsLitOncePerPixelAndEdgePixelsPerSample) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint64_t kPixels = uint64_t(WallFrame::kW) * WallFrame::kH;
  uint64_t edges[2] = {}, per_sample[2] = {};
  for (int box = 0; box < 2; ++box) {
    const WallFrame wall(box == 1);
    Fixture fx(context(), WallFrame::kW, WallFrame::kH, 4);
    fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
    const auto scene = fx.renderer.upload(wall.asset);
    const FrameStats stats = fx.renderer.render(wall.frame(*scene), *scene);
    ASSERT_EQ(stats.lights.size(), 1u);
    EXPECT_TRUE(stats.lights[0].camera_inside);
    EXPECT_EQ(stats.lights[0].lit_pixels, kPixels);
    EXPECT_TRUE(ran(stats, "msaa_edges"));
    edges[box] = stats.msaa_edge_pixels;
    per_sample[box] = stats.lights[0].pixels_per_sample;
    EXPECT_DOUBLE_EQ(stats.msaa_edge_share, double(edges[box]) / double(kPixels));
  }
  std::printf("flat wall: %llu edge pixels, %llu lit per sample; with the box: %llu edge pixels, %llu lit per sample\n",
              (unsigned long long)edges[0], (unsigned long long)per_sample[0], (unsigned long long)edges[1],
              (unsigned long long)per_sample[1]);
  EXPECT_EQ(edges[0], 0u);
  EXPECT_EQ(per_sample[0], 0u) << "every pixel of the wall lit once";
  EXPECT_GT(edges[1], 60u);
  EXPECT_LT(edges[1], kPixels / 4);
  EXPECT_EQ(per_sample[1], edges[1]) << "the edge pixels lit per sample, the rest once";
}

// The tiled pass counts its light evaluations (FrameStats::tiled_pixel_lights): one light over
// every pixel of the wall. At one sample one per pixel; at 4x the flat wall once per pixel too,
// and with the box each edge pixel's four samples apart (the same pixels the edge pass marks).
TEST_F(MsaaDeferred, TheTiledPassLightsAFlatPixelOnceAndAnEdgePixelPerSample) {
  constexpr uint64_t kPixels = uint64_t(WallFrame::kW) * WallFrame::kH;
  for (uint32_t samples : {1u, 4u}) {
    if (samples == 4 && (!has_4x(context()) || !context().info().storage_image_multisample)) continue;
    for (int box = 0; box < 2; ++box) {
      const WallFrame wall(box == 1);
      Fixture fx(context(), WallFrame::kW, WallFrame::kH, samples);
      fx.renderer.settings().lighting = LightingMethod::tiled;
      const auto scene = fx.renderer.upload(wall.asset);
      const FrameStats stats = fx.renderer.render(wall.frame(*scene), *scene);
      ASSERT_EQ(stats.lights_tiled, 1u);
      std::printf("%ux, %s: %llu light evaluations (%llu edge pixels)\n", samples, box ? "box" : "flat wall",
                  (unsigned long long)stats.tiled_pixel_lights, (unsigned long long)stats.msaa_edge_pixels);
      EXPECT_EQ(stats.tiled_pixel_lights, kPixels + 3 * stats.msaa_edge_pixels) << samples << "x, box " << box;
      if (samples == 4 && box == 1) {
        EXPECT_GT(stats.msaa_edge_pixels, 60u);
      }
    }
  }
}

// The edge bit outlives the stencil's wraps (multisampled, 126 light values; a wrap resets the
// other seven bits by a draw): of 300 lights, each holding the camera and lighting every pixel,
// every one lit the edge pixels per sample.
TEST_F(MsaaDeferred, TheEdgeBitOutlivesTheStencilWraps) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  const WallFrame wall(true);
  Fixture fx(context(), WallFrame::kW, WallFrame::kH, 4);
  fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
  const auto scene = fx.renderer.upload(wall.asset);
  FrameDescription f = wall.frame(*scene);
  const LocalLight light = f.lights[0];
  f.lights.clear();
  for (int i = 0; i < 300; ++i) {
    LocalLight l = light;
    l.intensity = 0.005f;
    l.position.x += 0.001f * float(i);
    f.lights.push_back(l);
  }
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.lights.size(), 300u);
  ASSERT_GT(stats.msaa_edge_pixels, 60u);
  for (std::size_t i = 0; i < stats.lights.size(); ++i)
    EXPECT_EQ(stats.lights[i].pixels_per_sample, stats.msaa_edge_pixels) << "light " << i;
}

// The weapon and a decal at 4x: a wall, a crate that moves (no decals) and the held gun, a
// solid decal box through the crate onto the wall and up to the eye. Away from every edge, 4x
// is 1x; the decal still skips the crate and the weapon (their samples are not receivers); and
// the gun's silhouette blends it with the wall behind, as the world's edges do.
TEST_F(MsaaDeferred, TheWeaponAndADecalResolveAt4x) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 160, kH = 90;
  SceneAsset asset;
  MaterialAsset grey, metal;
  grey.base_color = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  metal.base_color = glm::vec4(0.1f, 0.1f, 0.12f, 1.0f);
  const uint32_t g = add_material(asset, grey), m = add_material(asset, metal);
  add_box(asset, {6.0f, 3.0f, 0.2f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.5f, -3.0f}), g);
  const uint32_t crate_mesh = add_box(asset, {0.3f, 0.3f, 0.3f}, glm::translate(glm::mat4(1.0f), {0.0f, 1.0f, -2.5f}), g);
  const uint32_t gun_mesh = add_box(asset, {0.05f, 0.05f, 0.25f}, glm::mat4(1.0f), m);
  asset.instances.pop_back();  // the gun is placed per frame
  DecalSet decals;
  decals.size = 16;
  DecalKind solid;
  solid.name = "solid";
  solid.albedo = HostImage{16, 16, 4, PixelType::u8, {}};
  for (int i = 0; i < 16 * 16; ++i)
    for (const uint8_t c : {uint8_t(220), uint8_t(200), uint8_t(20), uint8_t(255)}) solid.albedo.pixels.push_back(std::byte{c});
  decals.kinds.push_back(solid);
  auto render = [&](uint32_t samples, bool decal, std::vector<float>* depth) {
    Fixture fx(context(), kW, kH, samples);
    fx.renderer.set_decals(decals);
    const auto scene = fx.renderer.upload(asset);
    const glm::mat4 cam = glm::inverse(glm::lookAt(glm::vec3(0.0f, 1.0f, -1.2f), glm::vec3(0.0f, 1.0f, -3.0f), glm::vec3(0, 1, 0)));
    FrameDescription f;
    f.view = make_view(cam, 1.0f, float(kW) / float(kH), 0.1f, 40.0f);
    f.ambient = glm::vec3(0.3f);
    scene->append_draws(asset, glm::mat4(1.0f), f.opaque);
    for (DrawPart& part : f.opaque)
      if (part.primitive == crate_mesh) part.flags |= kDrawNoDecals;
    DrawPart gun;
    gun.primitive = gun_mesh;
    gun.material = scene->primitives()[gun_mesh].material;
    gun.world = gun.prev_world = cam * glm::translate(glm::mat4(1.0f), {0.12f, -0.1f, -0.4f});
    f.weapon.push_back(gun);
    if (decal) {
      glm::mat4 box(1.0f);  // 2.5 wide, 2.2 deep, centred at (0, 1, -2) facing +Z
      box[0] = glm::vec4(2.5f, 0.0f, 0.0f, 0.0f);
      box[1] = glm::vec4(0.0f, 2.5f, 0.0f, 0.0f);
      box[2] = glm::vec4(0.0f, 0.0f, 2.2f, 0.0f);
      box[3] = glm::vec4(0.0f, 1.0f, -2.0f, 1.0f);
      f.decals.push_back({box, 0, 1.0f});
    }
    fx.renderer.render(f, *scene);
    if (depth) *depth = fx.renderer.read_depth();
    return fx.renderer.read_output();
  };
  std::vector<float> depth1, depth4;
  const HostImage one = render(1, true, &depth1), four = render(4, true, &depth4), four_bare = render(4, false, nullptr);
  // The largest channel difference between pixel i of `a` and pixel j of `b`.
  auto diff_at = [](const HostImage& a, std::size_t i, const HostImage& b, std::size_t j) {
    int worst = 0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(std::to_integer<int>(a.pixels[4 * i + c]) - std::to_integer<int>(b.pixels[4 * j + c])));
    return worst;
  };
  auto diff = [&](const HostImage& a, const HostImage& b, std::size_t i) { return diff_at(a, i, b, i); };
  // A pixel whose 3x3 neighbourhood at 1x is one class (weapon or world) and one colour.
  auto interior = [&](int x, int y) {
    if (x < 1 || y < 1 || x >= int(kW) - 1 || y >= int(kH) - 1) return false;
    const std::size_t i = std::size_t(y) * kW + x;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::size_t j = std::size_t(y + dy) * kW + (x + dx);
        if (encoding::is_weapon_depth(depth1[j]) != encoding::is_weapon_depth(depth1[i]) || diff_at(one, i, one, j) > 3)
          return false;
      }
    return true;
  };
  int inside = 0, inside_off = 0, weapon = 0, weapon_decalled = 0, silhouette = 0, blended = 0;
  for (int y = 0; y < int(kH); ++y)
    for (int x = 0; x < int(kW); ++x) {
      const std::size_t i = std::size_t(y) * kW + x;
      const bool is_weapon = encoding::is_weapon_depth(depth1[i]);
      if (interior(x, y)) {
        ++inside;
        inside_off += diff(one, four, i) > 2 ? 1 : 0;
        if (is_weapon) {
          ++weapon;
          weapon_decalled += diff(four, four_bare, i) > 0 ? 1 : 0;
        }
        continue;
      }
      // The gun's silhouette: a weapon pixel at 1x beside a world one.
      if (!is_weapon || x < 1 || y < 1 || x >= int(kW) - 1 || y >= int(kH) - 1) continue;
      bool beside_world = false;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        beside_world = beside_world || !encoding::is_weapon_depth(depth1[std::size_t(y + dy) * kW + (x + dx)]);
      if (!beside_world) continue;
      ++silhouette;
      blended += diff(one, four, i) > 8 ? 1 : 0;
    }
  // The crate: the world's interior pixels nearer than the wall (up and left of the centre,
  // inside the decal's box).
  const std::size_t wall = std::size_t(kH / 4) * kW + kW / 4;
  int crate = 0, crate_decalled = 0;
  for (int y = 0; y < int(kH); ++y)
    for (int x = 0; x < int(kW); ++x) {
      const std::size_t i = std::size_t(y) * kW + x;
      if (encoding::is_weapon_depth(depth1[i]) || !(depth1[i] < depth1[wall] - 0.01f) || !interior(x, y)) continue;
      ++crate;
      crate_decalled += diff(four, four_bare, i) > 0 ? 1 : 0;
    }
  std::printf("interior pixels %d (%d differ from 1x), weapon interior %d (%d changed by the decal), crate interior %d (%d "
              "changed), gun silhouette %d (%d blended)\n",
              inside, inside_off, weapon, weapon_decalled, crate, crate_decalled, silhouette, blended);
  EXPECT_GT(inside, int(kW * kH) / 2);
  EXPECT_LE(inside_off, inside / 100) << "away from the edges 4x is 1x";
  EXPECT_GT(weapon, 20);
  EXPECT_EQ(weapon_decalled, 0) << "the decal reached the weapon at 4x";
  EXPECT_GT(crate, 50);
  EXPECT_EQ(crate_decalled, 0) << "the decal reached the crate at 4x";
  EXPECT_GT(diff(four, four_bare, wall), 20) << "the decal is on the wall";
  EXPECT_GT(silhouette, 10);
  EXPECT_GT(blended, silhouette / 4) << "the gun's silhouette blends at 4x";
}

// Goldens at 4x: the Cornell box under a point light, a spot light and the sun (its creases and
// silhouettes lit per sample, the walls once), and FlightHelmet under the sun (lights_test.cpp's
// frames at one sample).
// `asset` at 320x180 and 4x with the frame `make_frame(scene, aspect)` gives, against the golden.
template <class MakeFrame>
void expect_4x_golden(const Context& ctx, const SceneAsset& asset, MakeFrame&& make_frame, const char* golden) {
  constexpr uint32_t kW = 320, kH = 180;
  Fixture fx(ctx, kW, kH, 4);
  const auto scene = fx.renderer.upload(asset);
  const FrameStats stats = fx.renderer.render(make_frame(*scene, float(kW) / float(kH)), *scene);
  EXPECT_GT(stats.msaa_edge_pixels, 0u);
  const auto r = testing::check_golden(golden, fx.renderer.read_output());
  EXPECT_TRUE(r.passed) << r.message;
}

TEST_F(MsaaDeferred, CornellBoxAt4xMatchesGolden) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  const CornellFrame cornell;
  expect_4x_golden(context(), cornell.asset, [&](const GpuScene& scene, float aspect) { return cornell.frame(scene, aspect); },
                   "msaa_cornellbox_4x");
}

TEST_F(MsaaDeferred, FlightHelmetUnderTheSunAt4xMatchesGolden) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  const SceneAsset asset = load_gltf(asset_path("gltf/FlightHelmet/FlightHelmet.gltf"));
  expect_4x_golden(context(), asset, [&](const GpuScene&, float aspect) { return smoke_frame(asset, aspect); },
                   "msaa_flighthelmet_sun_4x");
}

// The talk's alternating shadow taps: an edge pixel's four samples split the spot light's 4x4
// PCF kernel between them (four taps each) instead of each taking all sixteen. Off the edges
// nothing changes; on them the image stays within a small FLIP of every sample's full kernel.
TEST_F(MsaaDeferred, EdgeSamplesAlternateTheShadowTapsWithinAFlipBoundOfTheFullKernel) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  constexpr uint32_t kW = 192, kH = 108;
  const CornellFrame cornell;
  Fixture fx(context(), kW, kH, 4);
  fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
  fx.renderer.settings().shadow_map_size = 256;  // a wide penumbra, crossing many edges
  fx.renderer.settings().shadow_filter_taps = 16;
  const auto scene = fx.renderer.upload(cornell.asset);
  const FrameDescription f = cornell.shadowed_frame(*scene, float(kW) / float(kH));
  const FrameStats stats = fx.renderer.render(f, *scene);
  ASSERT_EQ(stats.shadow_maps, 1u);
  const HostImage alternate = fx.renderer.read_output();
  fx.renderer.settings().msaa_shadow_taps_alternate = false;
  fx.renderer.render(f, *scene);
  const HostImage full = fx.renderer.read_output();
  const double e = flip(full, alternate).mean;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < full.pixels.size(); i += 4)
    differing += std::equal(full.pixels.begin() + i, full.pixels.begin() + i + 3, alternate.pixels.begin() + i) ? 0 : 1;
  std::printf("alternating against full taps: mean FLIP %.5f, %zu pixels differ (%llu edge pixels)\n", e, differing,
              (unsigned long long)stats.msaa_edge_pixels);
  EXPECT_GT(differing, 0u) << "the edge samples took fewer taps";
  EXPECT_LE(differing, stats.msaa_edge_pixels) << "only edge pixels shade per sample";
  EXPECT_LT(e, 0.005);
}

// The three ways of lighting a multisampled G-buffer (MsaaLighting) on the shadowed Cornell
// box: edges (once per pixel, per sample on the edge pixels), the talk's (once per pixel, its
// shader looping over the samples its tests passed) and every sample on its own. All three are
// far closer to the 4x4 supersampled frame than one sample is, and close to each other; the
// stats say which ran and how many pixels each shaded per sample (every sample: all of them;
// the talk's: none, it loops instead).
TEST_F(MsaaDeferred, TheTalksSchemeEdgesAndEverySampleAgreeAndSayWhatTheyShadedPerSample) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  if (!context().info().post_depth_coverage) GTEST_SKIP() << "no VK_EXT_post_depth_coverage on " << context().info().name;
  constexpr uint32_t kW = 192, kH = 108;
  const CornellFrame cornell;
  auto render_ss = [&](uint32_t w, uint32_t h) {
    Fixture fx(context(), w, h, 1);
    fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
    const auto scene = fx.renderer.upload(cornell.asset);
    fx.renderer.render(cornell.shadowed_frame(*scene, float(w) / float(h)), *scene);
    return fx.renderer.read_output();
  };
  const HostImage reference = downsample_box(render_ss(4 * kW, 4 * kH), 4);
  const double e1 = flip(reference, render_ss(kW, kH)).mean;

  Fixture fx(context(), kW, kH, 4);
  fx.renderer.settings().lighting = LightingMethod::stencil_volumes;
  const auto scene = fx.renderer.upload(cornell.asset);
  const FrameDescription f = cornell.shadowed_frame(*scene, float(kW) / float(kH));
  HostImage image[3];
  FrameStats stats[3];
  for (int s = 0; s < 3; ++s) {
    fx.renderer.settings().msaa_lighting = MsaaLighting(s);
    stats[s] = fx.renderer.render(f, *scene);
    image[s] = fx.renderer.read_output();
    EXPECT_EQ(stats[s].msaa_lighting, msaa_lighting_name(MsaaLighting(s)));
    ASSERT_EQ(stats[s].lights.size(), 2u);
    ASSERT_EQ(stats[s].shadow_maps, 1u);
  }
  const FrameStats &edges = stats[0], &talk = stats[1], &every = stats[2];
  ASSERT_GT(edges.msaa_edge_pixels, 0u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(edges.lights[i].pixels_per_sample, 0u) << "light " << i;
    EXPECT_LE(edges.lights[i].pixels_per_sample, edges.msaa_edge_pixels) << "light " << i;
    EXPECT_EQ(talk.lights[i].pixels_per_sample, 0u) << "light " << i;
    EXPECT_EQ(every.lights[i].pixels_per_sample, every.lights[i].lit_pixels) << "light " << i;
    EXPECT_GT(every.lights[i].pixels_per_sample, 2 * edges.lights[i].pixels_per_sample) << "light " << i;
  }
  double against_reference[3], against_every[2];
  for (int s = 0; s < 3; ++s) against_reference[s] = flip(reference, image[s]).mean;
  for (int s = 0; s < 2; ++s) against_every[s] = flip(image[2], image[s]).mean;
  std::printf("mean FLIP against the 4x4 supersampled frame: 1x %.4f; 4x edges %.4f, talk %.4f, every sample %.4f; "
              "against every sample: edges %.5f, talk %.5f (%llu edge pixels)\n",
              e1, against_reference[0], against_reference[1], against_reference[2], against_every[0], against_every[1],
              (unsigned long long)edges.msaa_edge_pixels);
  for (int s = 0; s < 3; ++s) EXPECT_LT(against_reference[s], 0.6 * e1) << msaa_lighting_name(MsaaLighting(s));
  for (int s = 0; s < 2; ++s) EXPECT_LT(against_every[s], 0.01) << msaa_lighting_name(MsaaLighting(s));
  EXPECT_GT(against_every[0] + against_every[1], 0.0) << "the schemes light differently";
}

TEST_F(MsaaDeferred, MsaaSettingsOutOfRangeAreRefusedNamingTheSetting) {
  if (!has_4x(context())) GTEST_SKIP() << "no 4x on " << context().info().name;
  const WallFrame wall(false);
  Fixture fx(context(), WallFrame::kW, WallFrame::kH, 4);
  const auto scene = fx.renderer.upload(wall.asset);
  fx.renderer.settings().msaa_edge_depth = std::numeric_limits<float>::quiet_NaN();
  try {
    fx.renderer.render(wall.frame(*scene), *scene);
    ADD_FAILURE() << "a NaN threshold rendered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("msaa_edge_depth is nan"), std::string::npos) << e.what();
  }
  fx.renderer.settings().msaa_edge_depth = 0.02f;
  fx.renderer.settings().msaa_edge_normal = 2.0f;
  EXPECT_THROW(fx.renderer.render(wall.frame(*scene), *scene), Error);
  fx.renderer.settings().msaa_edge_normal = 0.95f;
  fx.renderer.settings().msaa_lighting = MsaaLighting::count;
  try {
    fx.renderer.render(wall.frame(*scene), *scene);
    ADD_FAILURE() << "an unknown MSAA lighting scheme rendered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("msaa_lighting"), std::string::npos) << e.what();
  }
  fx.renderer.settings().msaa_lighting = MsaaLighting::edges;
  EXPECT_EQ(fx.renderer.render(wall.frame(*scene), *scene).msaa_edge_pixels, 0u) << "the renderer still renders";
}

}  // namespace
}  // namespace halogen::render
