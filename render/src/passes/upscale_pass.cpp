// See upscale_pass.h.
#include "passes/upscale_pass.h"

#include <string>

#include "halogen/render/error.h"

namespace halogen::render {

namespace use {
// The blit's two ends (vkCmdBlitImage runs in the BLIT stage, not COPY's).
const ResourceUse blit_src{VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT};
const ResourceUse blit_dst{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT};
}  // namespace use

const Image& UpscalePass::display(uint32_t width, uint32_t height, VkFormat format) {
  if (display_ && display_.desc().width == width && display_.desc().height == height && display_.desc().format == format)
    return display_;
  VkFormatProperties props{};
  vkGetPhysicalDeviceFormatProperties(core_.ctx.physical_device(), format, &props);
  constexpr VkFormatFeatureFlags kNeeded =
      VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  if ((props.optimalTilingFeatures & kNeeded) != kNeeded)
    throw Error("dynamic resolution: the device cannot blit format " + std::to_string(int(format)) +
                " with a linear filter; render at the window's size");
  ImageDesc d;
  d.width = width;
  d.height = height;
  d.format = format;
  d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  display_ = Image(core_.ctx, d);
  return display_;
}

void UpscalePass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  const bool scaled = f.present != f.display;
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        if (scaled) {
          b.use(f.display, use::blit_src);
          b.use(f.present, use::blit_dst);
        }
        b.has_work(scaled, "the display is the window's size");
      },
      [this](VkCommandBuffer cmd) {
        const FrameState& fs = core_.frame;
        VkImageBlit2 region{VK_STRUCTURE_TYPE_IMAGE_BLIT_2};
        region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffsets[1] = {int32_t(fs.w), int32_t(fs.h), 1};
        region.dstOffsets[1] = {int32_t(fs.present_w), int32_t(fs.present_h), 1};
        VkBlitImageInfo2 info{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2};
        info.srcImage = display_.handle();
        info.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        info.dstImage = fs.present_image;
        info.dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
        info.regionCount = 1;
        info.pRegions = &region;
        info.filter = VK_FILTER_LINEAR;
        vkCmdBlitImage2(cmd, &info);
      });
}

}  // namespace halogen::render
