// PassModule: one pass (or feature) of the deferred frame, as the renderer's frame graph sees it.
// Every built-in pass is one (render/src/passes/), and DeferredRenderer::add_pass() takes more:
// each frame the renderer hands every module a PassContext, and the module adds its pass to the
// frame graph with what it reads and writes, whether it has work, and how to record it.
//
// Adding a pass is one new file (a PassModule) and one registration line (add_pass, or the
// frame order in deferred_renderer.cpp for a built-in one): docs/RENDERING.md "Adding a pass",
// tests/render/frame_graph_test.cpp's tint pass.
#pragma once

#include <array>
#include <cstdint>

#include <vulkan/vulkan.h>

#include "halogen/render/frame.h"
#include "halogen/render/frame_graph.h"

namespace halogen::render {

class Context;
class PipelineCache;
struct RendererSettings;

// What a pass module sees of the frame being built.
struct PassContext {
  const Context& ctx;
  const PipelineCache& cache;
  const FrameDescription& frame;
  const RendererSettings& settings;
  FrameStats& stats;
  FrameGraph& graph;
  uint32_t width = 0;
  uint32_t height = 0;
  // The G-buffer (RT0 accumulation, RT1 normals, RT2 motion and specular, RT3 albedo and sun
  // occlusion) and the depth-stencil, as graph resources, with their views and formats.
  std::array<ResourceId, 4> gbuffer{};
  std::array<VkImageView, 4> gbuffer_views{};
  std::array<VkFormat, 4> gbuffer_formats{};
  ResourceId depth = 0;
  // Samples per pixel of those (RendererDesc::samples): a pass drawing into them sets its
  // pipelines' GraphicsPipelineDesc::samples to match.
  uint32_t samples = 1;
  // The image the output pass writes (the offscreen output or the caller's).
  ResourceId display = 0;
  // Frames in flight: a pass that writes buffers or descriptor sets on the CPU keeps one per
  // slot (frames_in_flight of them) and uses frame_slot's; the slot's previous frame has finished.
  uint32_t frame_slot = 0;
  uint32_t frames_in_flight = 1;
};

class PassModule {
 public:
  virtual ~PassModule() = default;
  virtual const char* name() const = 0;
  // Adds this frame's pass (or passes) to `pc.graph`.
  virtual void add(PassContext& pc) = 0;
};

}  // namespace halogen::render
