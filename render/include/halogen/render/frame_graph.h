// FrameGraph: the frame as a list of passes that declare what they read and write. The renderer
// (deferred_renderer.cpp) adds its pass modules every frame in the talk's order; each pass states
// for every image and buffer it touches how (a ResourceUse: layout, pipeline stages, accesses)
// and whether it has work this frame. compile() then
//   - culls passes without work, and passes whose writes no later pass (and no kept resource)
//     reads, giving the reason for each (FrameStats::passes);
//   - derives the barriers: per pass, the layout transitions and execution and memory
//     dependencies that take each resource from its previous use to this one, and at the end of
//     the frame to the state the resource is kept in;
// and execute() records the surviving passes, each after its barriers and between two
// timestamps. compile() is plain CPU work over handles (tests/render/frame_graph_test.cpp checks
// the barriers it derives without a device); execute() is the only part that records commands.
//
// Models: Filament's FrameGraph (passes declare reads and writes, culling by reference count)
// and Granite's RenderGraph (uses per resource, barriers baked from them), kept to what
// Halogen's frame needs: passes run in the order they were added, no reordering, no aliasing
// (docs/RENDERING.md "The frame graph" says why).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace halogen::render {

// How a pass uses a resource. The access flags say whether it writes: any *_WRITE bit.
struct ResourceUse {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;  // images only
  VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 access = VK_ACCESS_2_NONE;
  bool writes() const;
};

// The uses Halogen's passes make.
namespace use {
// Colour attachment, cleared or overwritten (no read of what was there).
extern const ResourceUse color_write;
// Colour attachment loaded and blended into.
extern const ResourceUse color_blend;
// Depth-stencil attachment, tested and written.
extern const ResourceUse depth_stencil_write;
// The lighting passes' depth-stencil: depth tested (and sampled, by fragment and compute
// shaders) but never written, stencil tested and written.
extern const ResourceUse depth_read_stencil_write;
// Sampled by fragment or compute shaders.
extern const ResourceUse sampled;
// A depth-stencil image sampled (depth) in the lighting passes' layout (depth read-only).
extern const ResourceUse depth_sampled;
// A compute shader's storage image, read and written.
extern const ResourceUse storage_compute;
// A depth-only attachment (shadow maps), cleared and written.
extern const ResourceUse shadow_write;
// An image copied out (a readback: the capture pass).
extern const ResourceUse transfer_read;
// Buffers: written by a transfer (query results, readbacks), read as a conditional-rendering predicate.
extern const ResourceUse transfer_write;
extern const ResourceUse predicate;
}  // namespace use

using ResourceId = uint32_t;
using PassId = uint32_t;

// One image or buffer the graph tracks. `initial` is its state when the frame starts (an image
// in UNDEFINED: its contents are not needed, the first use may discard them); `final`, when
// `keep` is set, the state the frame must leave it in (read after the frame: readbacks, the
// next frame, presentation) and a reason no pass that writes it is culled.
struct GraphResource {
  std::string name;
  VkImage image = VK_NULL_HANDLE;  // one of image or buffer
  VkImageAspectFlags aspect = 0;
  VkBuffer buffer = VK_NULL_HANDLE;
  ResourceUse initial;
  bool keep = false;
  ResourceUse final;
};

// One barrier the graph derived: an image layout transition and/or dependency, or a buffer's.
struct GraphBarrier {
  ResourceId resource = 0;
  VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout new_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 src_stages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 src_access = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 dst_stages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 dst_access = VK_ACCESS_2_NONE;
};

struct GraphPass {
  std::string name;
  std::vector<std::pair<ResourceId, ResourceUse>> uses;  // in declaration order
  bool has_work = true;
  std::string idle_reason;  // why it has no work
  bool side_effects = false;  // never culled for want of a reader (writes outside the graph)
  std::function<void(VkCommandBuffer)> record;
  // compile() fills these:
  bool culled = false;
  std::string cull_reason;  // "no work: <idle_reason>" or "no consumer"
  std::vector<GraphBarrier> barriers;  // recorded before the pass
};

class FrameGraph;

// What a pass module is handed while it declares itself (FrameGraph::add_pass).
class PassBuilder {
 public:
  // This pass uses `resource` as `how`. A resource may be used once per pass.
  PassBuilder& use(ResourceId resource, const ResourceUse& how);
  // Whether the pass has anything to record this frame, and if not, why (shown in the stats).
  PassBuilder& has_work(bool work, std::string reason_if_not = {});
  // The pass writes something the graph does not track (the display image, host memory).
  PassBuilder& side_effects();

 private:
  friend class FrameGraph;
  explicit PassBuilder(GraphPass& pass) : pass_(pass) {}
  GraphPass& pass_;
};

class FrameGraph {
 public:
  // Clears the passes and resources of the previous frame (capacity is kept).
  void reset();
  ResourceId import_image(std::string name, VkImage image, VkImageAspectFlags aspect, const ResourceUse& initial);
  ResourceId import_buffer(std::string name, VkBuffer buffer, const ResourceUse& initial);
  // After the frame `resource` must be in `final` (and counts as read: its writers are kept).
  void keep(ResourceId resource, const ResourceUse& final);

  // Adds a pass: `setup` declares its uses and work, `record` records its commands into the
  // frame's command buffer (called by execute(), only if the pass survives compile()).
  PassId add_pass(std::string name, const std::function<void(PassBuilder&)>& setup,
                  std::function<void(VkCommandBuffer)> record);

  // Culls and derives the barriers (see the file comment). Call once, after the last add_pass.
  void compile();
  // The layout transitions that leave the kept images in their final layout (compile() fills them).
  const std::vector<GraphBarrier>& final_barriers() const { return final_barriers_; }

  // Records every surviving pass: its barriers, then `before(pass)`, its commands,
  // `after(pass)` (the renderer writes timestamps there), then the final barriers.
  void execute(VkCommandBuffer cmd, const std::function<void(PassId)>& before,
               const std::function<void(PassId)>& after) const;

  const std::vector<GraphPass>& passes() const { return passes_; }
  const std::vector<GraphResource>& resources() const { return resources_; }
  // Graphviz (dot) text of the compiled graph: passes as boxes (culled ones dashed, with the
  // reason), resources as ellipses, an edge per read and per write.
  std::string to_dot() const;

 private:
  std::vector<GraphResource> resources_;
  std::vector<GraphPass> passes_;
  std::vector<GraphBarrier> final_barriers_;
};

// Records `barriers` as one vkCmdPipelineBarrier2 (nothing if empty).
void record_barriers(VkCommandBuffer cmd, const std::vector<GraphResource>& resources,
                     const std::vector<GraphBarrier>& barriers);

}  // namespace halogen::render
