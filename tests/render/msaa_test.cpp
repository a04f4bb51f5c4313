// MSAA plumbing (issue 24, docs/plans/msaa.md step 1): the device's sample counts, pipelines at
// a sample count and with per-sample shading, and a multisampled target resolved. The deferred
// path's own MSAA builds on these. ctest label `msaa`.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "halogen/render/context.h"
#include "halogen/render/error.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/pipelines.h"
#include "halogen/render/vk_check.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

using MsaaPlumbing = testing::VulkanTest;

constexpr uint32_t kSize = 16;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;

bool is_lavapipe(const Context& ctx) { return ctx.info().driver.find("llvmpipe") != std::string::npos; }

TEST_F(MsaaPlumbing, TheDeviceReportsItsSampleCountsAndLavapipeHasOneAndFour) {
  const DeviceInfo& info = context().info();
  EXPECT_TRUE(info.sample_counts & VK_SAMPLE_COUNT_1_BIT);
  if (!is_lavapipe(context())) GTEST_SKIP() << "not lavapipe: " << info.driver << " renders " << sample_count_list(info.sample_counts);
  EXPECT_EQ(info.sample_counts, VkSampleCountFlags(VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT));
  EXPECT_EQ(sample_count_list(info.sample_counts), "1, 4");
  EXPECT_TRUE(info.sample_rate_shading);
  EXPECT_TRUE(info.storage_image_multisample);
}

// The triangle drawn at `samples` into a multisampled image (or a 1x one), resolved, read back.
std::vector<uint8_t> draw_triangle(const Context& ctx, VkSampleCountFlagBits samples, bool sample_shading) {
  PipelineCache cache(ctx, "");
  VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkPipelineLayout raw;
  HALOGEN_VK(vkCreatePipelineLayout(ctx.device(), &li, nullptr, &raw));
  const OwnedPipelineLayout layout(ctx.device(), raw);
  GraphicsPipelineDesc d;
  d.layout = layout;
  d.vertex_shader = "msaa_triangle.vert";
  d.fragment_shader = "msaa_coverage.frag";
  d.color_formats = {kFormat};
  d.cull = VK_CULL_MODE_NONE;
  d.samples = samples;
  d.sample_shading = sample_shading;
  const OwnedPipeline pipeline = create_graphics_pipeline(ctx, cache.handle(), d);

  ImageDesc target;
  target.width = target.height = kSize;
  target.format = kFormat;
  target.samples = samples;
  target.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const Image drawn(ctx, target);
  ImageDesc single = target;
  single.samples = VK_SAMPLE_COUNT_1_BIT;
  single.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;  // sampled: Image makes a view
  const Image resolved(ctx, single);
  const Buffer readback(ctx, kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  const bool multisampled = samples != VK_SAMPLE_COUNT_1_BIT;

  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, drawn.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    a.imageView = drawn.view();
    a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {kSize, kSize}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &a;
    vkCmdBeginRendering(cmd, &ri);
    const VkViewport viewport{0.0f, 0.0f, float(kSize), float(kSize), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {kSize, kSize}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    image_barrier(cmd, drawn.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT);
    const VkImage source = multisampled ? resolved.handle() : drawn.handle();
    if (multisampled) {
      image_barrier(cmd, resolved.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                    VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      VkImageResolve region{};
      region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.dstSubresource = region.srcSubresource;
      region.extent = {kSize, kSize, 1};
      vkCmdResolveImage(cmd, drawn.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, resolved.handle(),
                        VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
      image_barrier(cmd, resolved.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
    }
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {kSize, kSize, 1};
    vkCmdCopyImageToBuffer(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &copy);
  });
  std::vector<uint8_t> texels(kSize * kSize * 4);
  std::memcpy(texels.data(), readback.mapped(), texels.size());
  return texels;
}

// Where the triangle's edge (the diagonal x + y = kSize through pixel corners) leaves a pixel
// partly covered, 4x resolves to a fraction; 1x only has covered and empty pixels. Per-sample
// shading moves gl_FragCoord to each sample: its squared fraction averages 0.328, not 0.25.
TEST_F(MsaaPlumbing, FourSamplesCoverTheEdgeInPartsAndSampleShadingShadesEachSample) {
  const Context& ctx = context();
  if (!(ctx.info().sample_counts & VK_SAMPLE_COUNT_4_BIT)) GTEST_SKIP() << "no 4x on " << ctx.info().name;
  auto at = [](const std::vector<uint8_t>& t, uint32_t x, uint32_t y, int c) { return int(t[(y * kSize + x) * 4 + c]); };
  const std::vector<uint8_t> one = draw_triangle(ctx, VK_SAMPLE_COUNT_1_BIT, false);
  const std::vector<uint8_t> four = draw_triangle(ctx, VK_SAMPLE_COUNT_4_BIT, false);
  const std::vector<uint8_t> shaded = draw_triangle(ctx, VK_SAMPLE_COUNT_4_BIT, true);
  int partial_one = 0, partial_four = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const int r1 = at(one, x, y, 0), r4 = at(four, x, y, 0);
      partial_one += (r1 > 0 && r1 < 255) ? 1 : 0;
      if (r4 > 0 && r4 < 255) {
        ++partial_four;
        EXPECT_EQ(x + y, kSize - 1) << "a partial pixel off the diagonal at " << x << ", " << y;
      }
      if (x + y + 1 < kSize) {
        EXPECT_EQ(r4, 255) << x << ", " << y;  // wholly inside
      }
      if (x + y + 1 > kSize) {
        EXPECT_EQ(r4, 0) << x << ", " << y;  // wholly outside
      }
      if (x + y + 1 < kSize) {
        EXPECT_NEAR(at(four, x, y, 1), 64, 1) << "pixel rate: the centre's 0.25 at " << x << ", " << y;
        EXPECT_NEAR(at(shaded, x, y, 1), 84, 2) << "sample rate: the samples' 0.328 at " << x << ", " << y;
        EXPECT_NEAR(at(shaded, x, y, 2), 84, 2) << x << ", " << y;
      }
    }
  EXPECT_EQ(partial_one, 0);
  EXPECT_EQ(partial_four, int(kSize));  // every pixel the diagonal crosses
}

TEST_F(MsaaPlumbing, ACountTheDeviceLacksIsRefusedNamingTheCountsItHas) {
  const Context& ctx = context();
  VkSampleCountFlagBits missing = VK_SAMPLE_COUNT_1_BIT;
  for (uint32_t bit = VK_SAMPLE_COUNT_2_BIT; bit <= VK_SAMPLE_COUNT_64_BIT; bit <<= 1)
    if (!(ctx.info().sample_counts & bit)) {
      missing = VkSampleCountFlagBits(bit);
      break;
    }
  if (missing == VK_SAMPLE_COUNT_1_BIT) GTEST_SKIP() << "the device has every count";
  try {
    draw_triangle(ctx, missing, false);
    ADD_FAILURE() << missing << " samples were accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(std::to_string(missing) + " samples"), std::string::npos) << message;
    EXPECT_NE(message.find("renders " + sample_count_list(ctx.info().sample_counts)), std::string::npos) << message;
    EXPECT_NE(message.find("msaa_coverage.frag"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace halogen::render
