// Lightmaps at run time (issue 21, label `ibl`): the two device forms of a baked page (the talk's
// YUV in BC3, half floats) against the page, their bytes; and on the device a floor drawn with a
// hand-made lightmap, its pre-baked light and its sun occlusion per texel: the sun's stencil
// pre-pass marks exactly the half whose texels can see the sun (golden).
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "halogen/render/deferred_renderer.h"
#include "halogen/render/error.h"
#include "halogen/render/lightmap_texture.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/procedural.h"
#include "halogen/testing/golden.h"
#include "halogen/testing/vulkan_test.h"
#include "ibl_test_helpers.h"

namespace halogen::render {
namespace {

using testing::VulkanTest;
using namespace ibl_test;
constexpr uint32_t kW = 160, kH = 120;
constexpr uint32_t kPage = 64;

// A page: light red-ish on the left half (u < 0.5), blue-ish on the right, brighter towards +v,
// the sun occluded (0) on the left and visible (1) on the right.
LightmapSet two_halves() {
  LightmapSet set;
  set.page_size = kPage;
  HostImage page;
  page.width = page.height = kPage;
  page.type = PixelType::f32;
  page.pixels.resize(std::size_t(kPage) * kPage * 16);
  auto* px = reinterpret_cast<float*>(page.pixels.data());
  for (uint32_t y = 0; y < kPage; ++y)
    for (uint32_t x = 0; x < kPage; ++x) {
      const float ramp = 0.3f + 0.6f * float(y) / float(kPage - 1);
      const bool left = x < kPage / 2;
      const glm::vec4 v = left ? glm::vec4(0.9f * ramp, 0.25f * ramp, 0.2f * ramp, 0.0f)
                               : glm::vec4(0.2f * ramp, 0.3f * ramp, 1.1f * ramp, 1.0f);
      std::memcpy(px + (std::size_t(y) * kPage + x) * 4, &v, 16);
    }
  set.pages.push_back(page);
  LightmapPart part;  // add_plane's four corners: (-s, s), (s, s), (s, -s), (-s, -s) in x, z
  part.triangle_page = {0, 0};
  part.vertex_uv = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};
  part.vertex_page = {0, 0, 0, 0};
  set.parts.push_back(part);
  return set;
}

glm::vec4 page_texel(const LightmapSet& set, uint32_t x, uint32_t y) {
  const auto* px = reinterpret_cast<const float*>(set.pages[0].pixels.data()) + (std::size_t(y) * kPage + x) * 4;
  return {px[0], px[1], px[2], px[3]};
}

TEST(LightmapForms, HalfFloatsKeepThePageAndTheTalksYuvBc3KeepsItWithinItsSteps) {
  const LightmapSet set = two_halves();
  const LightmapTexels half = encode_lightmaps(set, LightmapFormat::half_float);
  const LightmapTexels bc3 = encode_lightmaps(set, LightmapFormat::yuv_bc3);
  EXPECT_EQ(half.bytes.size(), std::size_t(kPage) * kPage * 8);  // 8 bytes a texel
  EXPECT_EQ(bc3.bytes.size(), std::size_t(kPage) * kPage);       // 1 byte a texel
  double worst_half = 0.0, worst_bc3 = 0.0, worst_occlusion = 0.0, sum_bc3 = 0.0;
  for (uint32_t y = 0; y < kPage; ++y)
    for (uint32_t x = 0; x < kPage; ++x) {
      const glm::vec4 ref = page_texel(set, x, y);
      const glm::vec4 h = decode_lightmap_texel(half, 0, x, y), b = decode_lightmap_texel(bc3, 0, x, y);
      for (int c = 0; c < 3; ++c) {
        worst_half = std::max(worst_half, double(std::abs(h[c] - ref[c]) / std::max(ref[c], 1e-3f)));
        worst_bc3 = std::max(worst_bc3, double(std::abs(b[c] - ref[c])));
        sum_bc3 += std::abs(b[c] - ref[c]);
      }
      EXPECT_EQ(h.a, ref.a);
      worst_occlusion = std::max(worst_occlusion, double(std::abs(b.a - ref.a)));
    }
  EXPECT_LT(worst_half, 1e-3);  // half's 11 bits
  // Light in [0, 2]: Y to 8 bits over the alpha block's end points, chroma ratios in 5/6 bits.
  EXPECT_LT(worst_bc3, 0.05);
  EXPECT_LT(sum_bc3 / (3.0 * kPage * kPage), 0.01);
  EXPECT_LT(worst_occlusion, 0.02);  // 0 and 1 survive the 565 end points
  // The split and its inverse.
  const glm::vec3 c(0.7f, 0.2f, 1.4f);
  const glm::vec3 back = lightmap_from_yuv(lightmap_to_yuv(c, 0.5f));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], c[i], 1e-5f);
  EXPECT_FLOAT_EQ(lightmap_to_yuv(c, 0.5f).b, 0.5f);
}

struct Floor {
  SceneAsset asset;
  Floor() { add_plane(asset, 4.0f, glm::mat4(1.0f), add_material(asset, matte(glm::vec3(0.7f)))); }
  FrameDescription frame(const GpuScene& scene, bool lightmapped) const {
    FrameDescription f;
    // Straight down onto the floor, +x to the right of the image, -z up.
    f.view = make_view(glm::inverse(glm::lookAt(glm::vec3(0, 4.5f, 0.0f), glm::vec3(0.0f), glm::vec3(0, 0, -1))), 0.8f,
                       float(kW) / float(kH), 0.1f, 20.0f);
    scene.append_draws(asset, glm::mat4(1.0f), f.opaque);
    for (DrawPart& p : f.opaque) p.lightmap = lightmapped ? 0 : kNoLightmap;
    f.ambient = glm::vec3(0.1f);
    DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.1f, -1.0f, 0.05f));
    sun.intensity = 0.6f;
    f.suns.push_back(sun);
    return f;
  }
};

TEST_F(VulkanTest, AFloorDrawsItsLightmapAndTheSunReachesOnlyTheTexelsThatSeeItAndMatchesGolden) {
  Fixture fx(context(), kW, kH);
  const Floor floor;
  const LightmapSet set = two_halves();
  HostImage images[2];
  uint64_t marked[2] = {};
  for (int form = 0; form < 2; ++form) {
    const auto scene =
        fx.renderer.upload(floor.asset, &set, form == 0 ? LightmapFormat::yuv_bc3 : LightmapFormat::half_float);
    ASSERT_NE(scene->lightmaps(), nullptr);
    const FrameStats stats = fx.renderer.render(floor.frame(*scene, true), *scene);
    marked[form] = stats.sun_marked_pixels;
    images[form] = fx.renderer.read_output();
  }
  // Left of centre the lightmap is red and the sun occluded, right of it blue and sunlit (the
  // sun's white on top of it): the sun marks the floor's right half.
  for (const HostImage& img : images) {
    const glm::vec3 left = pixel(img, 30, kH / 2), right = pixel(img, kW - 30, kH / 2);
    EXPECT_GT(left.r, 1.6f * left.b) << left.r << " " << left.b;
    EXPECT_GT(right.b, 1.15f * right.r) << right.r << " " << right.b;
    EXPECT_GT(right.b, left.b + 0.3f);
  }
  double worst = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const glm::vec3 d = glm::abs(pixel(images[0], x, y) - pixel(images[1], x, y));
      worst = std::max(worst, double(std::max({d.r, d.g, d.b})));
    }
  EXPECT_LT(worst, 0.1) << "BC3 and half floats differ by " << worst * 255.0 << " of 255";
  const auto r = testing::check_golden("lightmap_floor_two_halves", images[0]);
  EXPECT_TRUE(r.passed) << r.message;

  // Without the lightmap the same floor is the ambient term's and the sun's everywhere: the
  // material's sun occlusion (1) lets the sun mark every pixel.
  const auto plain = fx.renderer.upload(floor.asset);
  const FrameStats stats = fx.renderer.render(floor.frame(*plain, false), *plain);
  const uint64_t floor_pixels = stats.sun_marked_pixels;
  EXPECT_GT(floor_pixels, uint64_t(kW) * kH * 3 / 4);  // the floor fills most of the image
  for (uint64_t m : marked) {
    EXPECT_GT(m, floor_pixels * 45 / 100) << m << " of " << floor_pixels;
    EXPECT_LT(m, floor_pixels * 55 / 100) << m << " of " << floor_pixels;
  }
  // A part naming a lightmap its scene does not have is refused, naming it.
  try {
    fx.renderer.render(floor.frame(*plain, true), *plain);
    ADD_FAILURE() << "rendered a lightmap part without lightmaps";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lightmap part 0 of 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halogen::render
