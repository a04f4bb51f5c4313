// CapturePass: the capture helper. A frame that asks for images (DeferredRenderer::submit's
// Capture: goldens, replay marker frames, G-buffer views, benches) copies them in its last pass
// into a host-visible buffer of its own frame slot; DeferredRenderer::finish() unpacks them once
// that frame's fence has signalled. A readback so waits only for the frame it reads, and the
// frames after it keep running. The graph orders the copies after the passes that wrote the
// images and puts the images back in the layouts they are kept in.
#pragma once

#include "passes/core.h"

namespace halogen::render {

class CapturePass : public PassModule {
 public:
  explicit CapturePass(Core& core) : core_(core) {}
  const char* name() const override { return "capture"; }
  // What the frame being prepared copies out (the output only when it renders offscreen).
  void request(const Capture& capture);
  void add(PassContext& pc) override;
  // After the slot's fence: the captured images into `result`.
  void read(FrameResult& result) const;

 private:
  enum class What : uint8_t { output, gbuffer0, gbuffer1, gbuffer2, gbuffer3, depth };
  struct Item {
    What what;
    VkDeviceSize offset = 0, bytes = 0;
    ResourceId resource = 0;  // this frame's graph id of the image
  };
  void record(VkCommandBuffer cmd) const;
  const Image& image(What what) const;
  HostImage host_layout(What what) const;  // the HostImage an item becomes, without pixels

  Core& core_;
  ResourceId buffer_resource_ = 0;
  struct PerFrameData {
    Buffer buffer;
    std::vector<Item> items;
    uint32_t w = 0, h = 0;
  };
  PerFrame<PerFrameData> per_frame_{core_.slot};
};

}  // namespace halogen::render
