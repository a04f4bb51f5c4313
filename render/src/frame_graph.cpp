// See frame_graph.h. compile() is two walks over the passes: backwards to cull (a pass is live
// when a later live pass, or the end of the frame, reads something it writes), forwards to
// derive each resource's barriers from its previous use.
#include "halogen/render/frame_graph.h"

#include <algorithm>
#include <sstream>

#include "halogen/render/error.h"

namespace halogen::render {
namespace {

constexpr VkAccessFlags2 kWriteBits =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT |
    VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;

bool reads(const ResourceUse& u) { return (u.access & ~kWriteBits) != 0; }

constexpr VkPipelineStageFlags2 kFragmentTests =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
constexpr VkPipelineStageFlags2 kShaders =
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

// A resource's state between uses, for barrier derivation.
struct Track {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 write_stages = VK_PIPELINE_STAGE_2_NONE;  // the last write (or transition)
  VkAccessFlags2 write_access = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 read_stages = VK_PIPELINE_STAGE_2_NONE;  // reads since then
  VkPipelineStageFlags2 visible_stages = VK_PIPELINE_STAGE_2_NONE;  // the last write is visible to these
  VkAccessFlags2 visible_access = VK_ACCESS_2_NONE;
};

// The barrier (if any) that takes `t` to use `u`, and the state after it.
bool transition(Track& t, bool is_image, const ResourceUse& u, GraphBarrier& b) {
  const bool layout_change = is_image && u.layout != t.layout;
  const bool had_access = t.write_stages != VK_PIPELINE_STAGE_2_NONE || t.read_stages != VK_PIPELINE_STAGE_2_NONE;
  b.old_layout = t.layout;
  b.new_layout = is_image ? u.layout : VK_IMAGE_LAYOUT_UNDEFINED;
  b.dst_stages = u.stages;
  b.dst_access = u.access;
  bool needed = false;
  if (layout_change || u.writes()) {
    // Writes (and transitions, which write) wait for every access since the last write and
    // make that write available; a write after reads only needs the execution dependency.
    needed = layout_change || had_access;
    b.src_stages = t.write_stages | t.read_stages;
    b.src_access = t.write_access;
    t.layout = b.new_layout;
    if (u.writes()) {
      t.write_stages = u.stages;
      t.write_access = u.access & kWriteBits;
      t.visible_stages = VK_PIPELINE_STAGE_2_NONE;
      t.visible_access = VK_ACCESS_2_NONE;
      t.read_stages = VK_PIPELINE_STAGE_2_NONE;
    } else {
      // A transition for a read: later uses in other stages chain on this one's stages.
      t.write_stages = u.stages;
      t.write_access = VK_ACCESS_2_NONE;
      t.visible_stages = u.stages;
      t.visible_access = u.access;
      t.read_stages = VK_PIPELINE_STAGE_2_NONE;
    }
  } else {
    // A read in the same layout: it needs the last write made visible to its stages and accesses.
    const bool visible = (u.stages & ~t.visible_stages) == 0 && (u.access & ~t.visible_access) == 0;
    needed = t.write_stages != VK_PIPELINE_STAGE_2_NONE && !visible;
    b.src_stages = t.write_stages;
    b.src_access = t.write_access;
    if (needed) {
      t.visible_stages |= u.stages;
      t.visible_access |= u.access;
    }
    t.read_stages |= u.stages;
  }
  if (needed && b.src_stages == VK_PIPELINE_STAGE_2_NONE) b.src_access = VK_ACCESS_2_NONE;
  return needed;
}

Track initial_track(const GraphResource& r) {
  Track t;
  t.layout = r.image ? r.initial.layout : VK_IMAGE_LAYOUT_UNDEFINED;
  if (r.initial.writes()) {
    t.write_stages = r.initial.stages;
    t.write_access = r.initial.access & kWriteBits;
  } else {
    t.read_stages = r.initial.stages;
  }
  return t;
}

}  // namespace

bool ResourceUse::writes() const { return (access & kWriteBits) != 0; }

namespace use {
const ResourceUse color_write{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
const ResourceUse color_blend{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
const ResourceUse depth_stencil_write{
    VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, kFragmentTests,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT};
const ResourceUse depth_read_stencil_write{
    VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL, kFragmentTests | kShaders,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
const ResourceUse sampled{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, kShaders, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
const ResourceUse depth_sampled{VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL, kShaders,
                                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
const ResourceUse storage_compute{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                  VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
const ResourceUse shadow_write{
    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, kFragmentTests,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT};
const ResourceUse transfer_write{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT};
const ResourceUse transfer_read{VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                                VK_ACCESS_2_TRANSFER_READ_BIT};
const ResourceUse predicate{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT,
                            VK_ACCESS_2_CONDITIONAL_RENDERING_READ_BIT_EXT};
}  // namespace use

PassBuilder& PassBuilder::use(ResourceId resource, const ResourceUse& how) {
  for (const auto& [r, u] : pass_.uses)
    if (r == resource)
      throw Error("frame graph: pass '" + pass_.name + "' declares resource " + std::to_string(resource) + " twice");
  pass_.uses.emplace_back(resource, how);
  return *this;
}

PassBuilder& PassBuilder::has_work(bool work, std::string reason_if_not) {
  pass_.has_work = work;
  pass_.idle_reason = work ? std::string() : std::move(reason_if_not);
  return *this;
}

PassBuilder& PassBuilder::side_effects() {
  pass_.side_effects = true;
  return *this;
}

void FrameGraph::reset() {
  resources_.clear();
  passes_.clear();
  final_barriers_.clear();
}

ResourceId FrameGraph::import_image(std::string name, VkImage image, VkImageAspectFlags aspect,
                                    const ResourceUse& initial) {
  GraphResource r;
  r.name = std::move(name);
  r.image = image;
  r.aspect = aspect;
  r.initial = initial;
  resources_.push_back(std::move(r));
  return static_cast<ResourceId>(resources_.size() - 1);
}

ResourceId FrameGraph::import_buffer(std::string name, VkBuffer buffer, const ResourceUse& initial) {
  GraphResource r;
  r.name = std::move(name);
  r.buffer = buffer;
  r.initial = initial;
  resources_.push_back(std::move(r));
  return static_cast<ResourceId>(resources_.size() - 1);
}

void FrameGraph::keep(ResourceId resource, const ResourceUse& final) {
  resources_.at(resource).keep = true;
  resources_.at(resource).final = final;
}

PassId FrameGraph::add_pass(std::string name, const std::function<void(PassBuilder&)>& setup,
                            std::function<void(VkCommandBuffer)> record) {
  GraphPass pass;
  pass.name = std::move(name);
  pass.record = std::move(record);
  passes_.push_back(std::move(pass));
  PassBuilder builder(passes_.back());
  setup(builder);
  for (const auto& [r, u] : passes_.back().uses)
    if (r >= resources_.size())
      throw Error("frame graph: pass '" + passes_.back().name + "' uses resource " + std::to_string(r) +
                  ", which was not imported");
  return static_cast<PassId>(passes_.size() - 1);
}

void FrameGraph::compile() {
  // Cull, last pass first: `live` marks resources a later live pass (or the frame's end) reads.
  std::vector<uint8_t> live(resources_.size(), 0);
  for (std::size_t r = 0; r < resources_.size(); ++r) live[r] = resources_[r].keep ? 1 : 0;
  for (std::size_t i = passes_.size(); i-- > 0;) {
    GraphPass& p = passes_[i];
    p.barriers.clear();
    p.culled = false;
    p.cull_reason.clear();
    if (!p.has_work) {
      p.culled = true;
      p.cull_reason = "no work" + (p.idle_reason.empty() ? std::string() : ": " + p.idle_reason);
      continue;
    }
    bool needed = p.side_effects;
    for (const auto& [r, u] : p.uses) needed = needed || (u.writes() && live[r]);
    if (!needed) {
      p.culled = true;
      p.cull_reason = "no consumer";
      continue;
    }
    for (const auto& [r, u] : p.uses)
      if (u.writes() && !reads(u)) live[r] = 0;  // overwritten here: earlier contents are not needed
    for (const auto& [r, u] : p.uses)
      if (reads(u)) live[r] = 1;
  }

  // Barriers, first pass first.
  std::vector<Track> tracks;
  tracks.reserve(resources_.size());
  for (const GraphResource& r : resources_) tracks.push_back(initial_track(r));
  for (GraphPass& p : passes_) {
    if (p.culled) continue;
    for (const auto& [r, u] : p.uses) {
      GraphBarrier b;
      b.resource = r;
      if (transition(tracks[r], resources_[r].image != VK_NULL_HANDLE, u, b)) p.barriers.push_back(b);
    }
  }
  final_barriers_.clear();
  // A kept image whose last layout differs goes to its final one. Nothing more: what reads it
  // after the frame is a later submission, ordered by the frame's fence or semaphore and by its
  // own barrier (the readbacks'), so a dependency in the same layout would add nothing.
  for (ResourceId r = 0; r < resources_.size(); ++r) {
    if (!resources_[r].keep || !resources_[r].image || tracks[r].layout == resources_[r].final.layout) continue;
    GraphBarrier b;
    b.resource = r;
    if (transition(tracks[r], resources_[r].image != VK_NULL_HANDLE, resources_[r].final, b))
      final_barriers_.push_back(b);
  }
}

void record_barriers(VkCommandBuffer cmd, const std::vector<GraphResource>& resources,
                     const std::vector<GraphBarrier>& barriers) {
  if (barriers.empty()) return;
  VkImageMemoryBarrier2 images[32];
  VkBufferMemoryBarrier2 buffers[32];
  uint32_t image_count = 0, buffer_count = 0;
  for (const GraphBarrier& b : barriers) {
    const GraphResource& r = resources[b.resource];
    if (r.image) {
      if (image_count == 32) throw Error("frame graph: more than 32 image barriers before one pass");
      VkImageMemoryBarrier2& ib = images[image_count++];
      ib = VkImageMemoryBarrier2{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
      ib.srcStageMask = b.src_stages;
      ib.srcAccessMask = b.src_access;
      ib.dstStageMask = b.dst_stages;
      ib.dstAccessMask = b.dst_access;
      ib.oldLayout = b.old_layout;
      ib.newLayout = b.new_layout;
      ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      ib.image = r.image;
      ib.subresourceRange = {r.aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
    } else {
      if (buffer_count == 32) throw Error("frame graph: more than 32 buffer barriers before one pass");
      VkBufferMemoryBarrier2& bb = buffers[buffer_count++];
      bb = VkBufferMemoryBarrier2{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
      bb.srcStageMask = b.src_stages;
      bb.srcAccessMask = b.src_access;
      bb.dstStageMask = b.dst_stages;
      bb.dstAccessMask = b.dst_access;
      bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      bb.buffer = r.buffer;
      bb.size = VK_WHOLE_SIZE;
    }
  }
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = image_count;
  dep.pImageMemoryBarriers = images;
  dep.bufferMemoryBarrierCount = buffer_count;
  dep.pBufferMemoryBarriers = buffers;
  vkCmdPipelineBarrier2(cmd, &dep);
}

void FrameGraph::execute(VkCommandBuffer cmd, const std::function<void(PassId)>& before,
                         const std::function<void(PassId)>& after) const {
  for (PassId i = 0; i < passes_.size(); ++i) {
    const GraphPass& p = passes_[i];
    if (p.culled) continue;
    record_barriers(cmd, resources_, p.barriers);
    if (before) before(i);
    if (p.record) p.record(cmd);
    if (after) after(i);
  }
  record_barriers(cmd, resources_, final_barriers_);
}

std::string FrameGraph::to_dot() const {
  std::ostringstream out;
  out << "digraph frame {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n";
  for (std::size_t r = 0; r < resources_.size(); ++r)
    out << "  r" << r << " [shape=ellipse, label=\"" << resources_[r].name << (resources_[r].keep ? " (kept)" : "")
        << "\"];\n";
  for (std::size_t i = 0; i < passes_.size(); ++i) {
    const GraphPass& p = passes_[i];
    out << "  p" << i << " [shape=box, label=\"" << p.name;
    if (p.culled) out << "\\n(" << p.cull_reason << ")\", style=dashed";
    else out << "\", style=filled, fillcolor=\"#dde8f5\"";
    out << "];\n";
    for (const auto& [r, u] : p.uses) {
      if (reads(u)) out << "  r" << r << " -> p" << i << ";\n";
      if (u.writes()) out << "  p" << i << " -> r" << r << " [color=\"#c0392b\"];\n";
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace halogen::render
