// See capture_pass.h.
#include "passes/capture_pass.h"

#include <cstring>

namespace halogen::render {

const Image& CapturePass::image(What what) const {
  switch (what) {
    case What::output: return core_.output;
    case What::depth: return core_.resolved_depth();
    default: return core_.resolved(uint32_t(what) - uint32_t(What::gbuffer0));
  }
}

HostImage CapturePass::host_layout(What what) const {
  HostImage image;
  image.width = per_frame_->w;
  image.height = per_frame_->h;
  image.channels = 4;
  image.type = PixelType::u8;
  // The talk's targets are all 32 bits per texel (RT1 two f16); the reference mode's RT0 is four
  // f16 and its RT1 two f32. Depth copies as 32-bit texels (D24 in the low bits, or a float).
  if (what == What::gbuffer1) {
    image.channels = 2;
    image.type = core_.reference ? PixelType::f32 : PixelType::f16;
  } else if (what == What::gbuffer0 && core_.reference) {
    image.type = PixelType::f16;
  } else if (what == What::depth) {
    image.channels = 1;
    image.type = PixelType::f32;
  }
  return image;
}

void CapturePass::request(const Capture& capture) {
  PerFrameData& pf = *per_frame_;
  pf.items.clear();
  pf.w = core_.frame.w;
  pf.h = core_.frame.h;
  auto add = [&](What what) {
    Item item{what};
    item.offset = pf.items.empty() ? 0 : pf.items.back().offset + pf.items.back().bytes;
    item.bytes = VkDeviceSize(pf.w) * pf.h * host_layout(what).bytes_per_pixel();
    pf.items.push_back(item);
  };
  if (capture.output && core_.frame.offscreen) add(What::output);
  for (uint32_t i = 0; i < kGBufferTargets; ++i)
    if (capture.gbuffer[i]) add(What(uint32_t(What::gbuffer0) + i));
  if (capture.depth) add(What::depth);
  const VkDeviceSize bytes = pf.items.empty() ? 0 : pf.items.back().offset + pf.items.back().bytes;
  if (bytes > pf.buffer.size()) pf.buffer = Buffer(core_.ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
}

void CapturePass::add(PassContext& pc) {
  PerFrameData& pf = *per_frame_;
  const FrameState& f = core_.frame;
  if (!pf.items.empty()) {
    const ResourceUse idle{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE};
    buffer_resource_ = pc.graph.import_buffer("capture readback", pf.buffer.handle(), idle);
  }
  for (Item& item : pf.items)
    item.resource = item.what == What::output ? f.display
                    : item.what == What::depth ? f.resolved_depth
                                               : f.resolved[uint32_t(item.what) - uint32_t(What::gbuffer0)];
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        for (const Item& item : pf.items) b.use(item.resource, use::transfer_read);
        if (!pf.items.empty()) b.use(buffer_resource_, use::transfer_write);
        b.side_effects();  // host memory
        b.has_work(!pf.items.empty(), "nothing to read back");
      },
      [this](VkCommandBuffer cmd) { record(cmd); });
}

void CapturePass::record(VkCommandBuffer cmd) const {
  const PerFrameData& pf = *per_frame_;
  for (const Item& item : pf.items) {
    const Image& img = image(item.what);
    VkBufferImageCopy copy{};
    copy.bufferOffset = item.offset;
    copy.imageSubresource = {item.what == What::depth ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT)
                                                      : VkImageAspectFlags(VK_IMAGE_ASPECT_COLOR_BIT),
                             0, 0, 1};
    copy.imageExtent = {pf.w, pf.h, 1};
    vkCmdCopyImageToBuffer(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pf.buffer.handle(), 1, &copy);
  }
  // The fence orders device work before the host's wait, but makes no write visible to the host:
  // that takes a dependency into the host's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                 VK_ACCESS_2_HOST_READ_BIT);
}

void CapturePass::read(FrameResult& result) const {
  const PerFrameData& pf = *per_frame_;
  for (const Item& item : pf.items) {
    const auto* bytes = static_cast<const std::byte*>(pf.buffer.mapped()) + item.offset;
    if (item.what == What::depth) {
      const std::size_t n = std::size_t(pf.w) * pf.h;
      result.depth.resize(n);
      const bool d24 = core_.depth_format == VK_FORMAT_D24_UNORM_S8_UINT;
      for (std::size_t i = 0; i < n; ++i) {
        uint32_t texel;
        std::memcpy(&texel, bytes + 4 * i, 4);
        if (d24) {
          result.depth[i] = float(texel & 0xFFFFFFu) / float(0xFFFFFF);
        } else {
          std::memcpy(&result.depth[i], &texel, 4);
        }
      }
      continue;
    }
    HostImage image = host_layout(item.what);
    image.pixels.assign(bytes, bytes + item.bytes);
    if (item.what == What::output) {
      result.output = std::move(image);
    } else {
      result.gbuffer[uint32_t(item.what) - uint32_t(What::gbuffer0)] = std::move(image);
    }
  }
}

}  // namespace halogen::render
