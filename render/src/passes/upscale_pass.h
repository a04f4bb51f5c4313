// UpscalePass: dynamic resolution's last step. When the caller's image (a swapchain image) is
// larger than the renderer's size, the output or post pass writes a display image of the
// renderer's size (this module's, in the caller's format) and this pass blits it, filtered,
// onto the caller's image; the overlay then draws there at the full size. When the sizes are
// equal the caller's image is the display and the pass has no work.
#pragma once

#include "passes/core.h"

namespace halogen::render {

class UpscalePass : public PassModule {
 public:
  explicit UpscalePass(Core& core) : core_(core) {}
  const char* name() const override { return "upscale"; }
  // The display image a scaled frame renders into, made at the renderer's size the first time
  // one is asked for after a resize. Throws render::Error when the device cannot blit `format`
  // with a linear filter.
  const Image& display(uint32_t width, uint32_t height, VkFormat format);
  // After the device is idle (a resize): the next scaled frame makes the image again.
  void release() { display_ = Image(); }
  void add(PassContext& pc) override;

 private:
  Core& core_;
  Image display_;
};

}  // namespace halogen::render
