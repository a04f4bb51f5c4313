// The frame graph: culling and barrier derivation checked as data (no device), then a pass added
// from outside the renderer (a full-screen tint: one file's worth of module and one add_pass line)
// drawing into a real frame, with the graph's barriers clean under the validation layer.
#include <gtest/gtest.h>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/frame_graph.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/pipelines.h"
#include "halogen/render/procedural.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/render_pass.h"
#include "halogen/testing/vulkan_test.h"

namespace halogen::render {
namespace {

// Distinct fake handles: compile() never dereferences them.
VkImage fake_image(uintptr_t n) { return reinterpret_cast<VkImage>(n); }

const ResourceUse kDiscard{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE};

struct Graph {
  FrameGraph g;
  ResourceId color, depth, shadow, display;
  Graph() {
    color = g.import_image("color", fake_image(1), VK_IMAGE_ASPECT_COLOR_BIT, kDiscard);
    depth = g.import_image("depth", fake_image(2), VK_IMAGE_ASPECT_DEPTH_BIT, kDiscard);
    shadow = g.import_image("shadow", fake_image(3), VK_IMAGE_ASPECT_DEPTH_BIT, use::sampled);
    display = g.import_image("display", fake_image(4), VK_IMAGE_ASPECT_COLOR_BIT, kDiscard);
  }
  const GraphPass& pass(const std::string& name) const {
    for (const GraphPass& p : g.passes())
      if (p.name == name) return p;
    throw std::runtime_error("no pass " + name);
  }
};

TEST(FrameGraph, PassesWithoutWorkOrWithoutAReaderAreCulledWithTheirReason) {
  Graph t;
  t.g.add_pass("fill", [&](PassBuilder& b) { b.use(t.color, use::color_write).use(t.depth, use::depth_stencil_write); }, {});
  t.g.add_pass("idle", [&](PassBuilder& b) { b.use(t.color, use::color_blend).has_work(false, "nothing to draw"); }, {});
  // Writes the shadow map, which nothing after it reads and nothing keeps.
  t.g.add_pass("orphan", [&](PassBuilder& b) { b.use(t.shadow, use::shadow_write); }, {});
  t.g.add_pass("present", [&](PassBuilder& b) { b.use(t.color, use::sampled).use(t.display, use::color_write).side_effects(); }, {});
  t.g.compile();
  EXPECT_FALSE(t.pass("fill").culled);
  EXPECT_TRUE(t.pass("idle").culled);
  EXPECT_EQ(t.pass("idle").cull_reason, "no work: nothing to draw");
  EXPECT_TRUE(t.pass("orphan").culled);
  EXPECT_EQ(t.pass("orphan").cull_reason, "no consumer");
  EXPECT_FALSE(t.pass("present").culled);
}

TEST(FrameGraph, AWriterIsKeptOnlyWhenALaterReaderIsNotOverwrittenFirst) {
  Graph t;
  t.g.add_pass("first", [&](PassBuilder& b) { b.use(t.color, use::color_write); }, {});
  // A full overwrite (cleared, nothing read) makes "first" dead: no one sees what it wrote.
  t.g.add_pass("second", [&](PassBuilder& b) { b.use(t.color, use::color_write); }, {});
  t.g.add_pass("present", [&](PassBuilder& b) { b.use(t.color, use::sampled).use(t.display, use::color_write).side_effects(); }, {});
  t.g.compile();
  EXPECT_TRUE(t.pass("first").culled);
  EXPECT_FALSE(t.pass("second").culled);
  // Kept resources count as read at the end of the frame.
  Graph k;
  k.g.add_pass("shadow", [&](PassBuilder& b) { b.use(k.shadow, use::shadow_write); }, {});
  k.g.keep(k.shadow, use::sampled);
  k.g.compile();
  EXPECT_FALSE(k.pass("shadow").culled);
}

TEST(FrameGraph, BarriersFollowEachResourceFromUseToUse) {
  Graph t;
  t.g.add_pass("geometry", [&](PassBuilder& b) { b.use(t.color, use::color_write).use(t.depth, use::depth_stencil_write); }, {});
  t.g.add_pass("decals", [&](PassBuilder& b) { b.use(t.color, use::color_blend).use(t.depth, use::depth_read_stencil_write); }, {});
  t.g.add_pass("lighting", [&](PassBuilder& b) { b.use(t.color, use::color_blend).use(t.depth, use::depth_read_stencil_write).use(t.shadow, use::sampled); }, {});
  t.g.add_pass("output", [&](PassBuilder& b) { b.use(t.color, use::sampled).use(t.depth, use::depth_sampled).use(t.display, use::color_write).side_effects(); }, {});
  t.g.keep(t.color, use::sampled);
  t.g.compile();

  // geometry: both targets from UNDEFINED (contents discarded), waiting on nothing.
  const GraphPass& geometry = t.pass("geometry");
  ASSERT_EQ(geometry.barriers.size(), 2u);
  EXPECT_EQ(geometry.barriers[0].old_layout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(geometry.barriers[0].new_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(geometry.barriers[0].src_access, VK_ACCESS_2_NONE);
  EXPECT_EQ(geometry.barriers[1].new_layout, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);

  // decals: colour stays an attachment (a write-after-write dependency, no transition); depth
  // becomes read-only with the stencil writable.
  const GraphPass& decals = t.pass("decals");
  ASSERT_EQ(decals.barriers.size(), 2u);
  EXPECT_EQ(decals.barriers[0].old_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(decals.barriers[0].new_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(decals.barriers[0].src_access, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  EXPECT_EQ(decals.barriers[1].new_layout, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL);
  EXPECT_NE(decals.barriers[1].src_access & VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, 0u);

  // lighting: the shadow map was already sampled when the frame began, so no barrier for it.
  const GraphPass& lighting = t.pass("lighting");
  for (const GraphBarrier& b : lighting.barriers) EXPECT_NE(b.resource, t.shadow);

  // output: colour becomes a texture after the lighting's blends; depth keeps its layout, and
  // the stencil writes before it are made visible to the shader's reads.
  const GraphPass& output = t.pass("output");
  bool color_to_sampled = false, depth_visible = false;
  for (const GraphBarrier& b : output.barriers) {
    if (b.resource == t.color)
      color_to_sampled = b.old_layout == VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL &&
                         b.new_layout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL &&
                         (b.src_access & VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT) &&
                         (b.dst_access & VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    if (b.resource == t.depth)
      depth_visible = b.old_layout == b.new_layout && (b.src_access & VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  }
  EXPECT_TRUE(color_to_sampled);
  EXPECT_TRUE(depth_visible);
  // Kept in the layout it was last used in: no final barrier.
  EXPECT_TRUE(t.g.final_barriers().empty());
}

TEST(FrameGraph, AReadAfterAReadInTheSameLayoutNeedsNoBarrierAndAWriteWaitsForBoth) {
  Graph t;
  t.g.add_pass("write", [&](PassBuilder& b) { b.use(t.shadow, use::shadow_write); }, {});
  t.g.add_pass("read1", [&](PassBuilder& b) { b.use(t.shadow, use::sampled).use(t.color, use::color_write); }, {});
  t.g.add_pass("read2", [&](PassBuilder& b) { b.use(t.shadow, use::sampled).use(t.color, use::color_blend); }, {});
  t.g.add_pass("rewrite", [&](PassBuilder& b) { b.use(t.shadow, use::shadow_write).use(t.color, use::color_blend); }, {});
  t.g.keep(t.shadow, use::sampled);
  t.g.keep(t.color, use::color_blend);
  t.g.compile();
  for (const GraphBarrier& b : t.pass("read2").barriers) EXPECT_NE(b.resource, t.shadow);
  bool waited = false;
  for (const GraphBarrier& b : t.pass("rewrite").barriers)
    if (b.resource == t.shadow)
      waited = b.old_layout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL && (b.src_stages & VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
  EXPECT_TRUE(waited);
  // The frame ends with the shadow map sampled again.
  ASSERT_EQ(t.g.final_barriers().size(), 1u);
  EXPECT_EQ(t.g.final_barriers()[0].new_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

TEST(FrameGraph, DeclaringAResourceTwiceInOnePassOrAnUnknownOneIsRefused) {
  Graph t;
  EXPECT_THROW(t.g.add_pass("twice", [&](PassBuilder& b) { b.use(t.color, use::color_write).use(t.color, use::sampled); }, {}),
               Error);
  EXPECT_THROW(t.g.add_pass("unknown", [&](PassBuilder& b) { b.use(99, use::sampled); }, {}), Error);
}

TEST(FrameGraph, TheDotDumpNamesPassesResourcesAndCullReasons) {
  Graph t;
  t.g.add_pass("fill", [&](PassBuilder& b) { b.use(t.color, use::color_write); }, {});
  t.g.add_pass("idle", [&](PassBuilder& b) { b.use(t.color, use::color_blend).has_work(false, "no lights"); }, {});
  t.g.add_pass("present", [&](PassBuilder& b) { b.use(t.color, use::sampled).use(t.display, use::color_write).side_effects(); }, {});
  t.g.compile();
  const std::string dot = t.g.to_dot();
  EXPECT_NE(dot.find("digraph frame"), std::string::npos);
  EXPECT_NE(dot.find("label=\"fill\""), std::string::npos);
  EXPECT_NE(dot.find("idle\\n(no work: no lights)"), std::string::npos);
  EXPECT_NE(dot.find("label=\"color\""), std::string::npos);
}

// A pass from outside the renderer: multiplies RT0's accumulation by a colour (a full-screen
// triangle blended with the constant colour), after the lighting and before the output.
class TintPass : public PassModule {
 public:
  TintPass(const Context& ctx, const PipelineCache& cache, VkFormat accumulation, glm::vec3 tint) : tint_(tint) {
    VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    VkPipelineLayout layout;
    HALOGEN_VK(vkCreatePipelineLayout(ctx.device(), &li, nullptr, &layout));
    layout_ = OwnedPipelineLayout(ctx.device(), layout);
    GraphicsPipelineDesc d;
    d.layout = layout_;
    d.vertex_shader = "fullscreen.vert";
    d.fragment_shader = "tint.frag";
    d.color_formats = {accumulation};
    d.cull = VK_CULL_MODE_NONE;
    VkPipelineColorBlendAttachmentState multiply{};
    multiply.blendEnable = VK_TRUE;
    multiply.srcColorBlendFactor = VK_BLEND_FACTOR_ZERO;  // dst * constant
    multiply.dstColorBlendFactor = VK_BLEND_FACTOR_CONSTANT_COLOR;
    multiply.colorBlendOp = VK_BLEND_OP_ADD;
    multiply.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    multiply.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    multiply.alphaBlendOp = VK_BLEND_OP_ADD;
    multiply.colorWriteMask = 0xF;
    d.blend = {multiply};
    d.blend_constants = true;
    pipeline_ = create_graphics_pipeline(ctx, cache.handle(), d);
  }
  const char* name() const override { return "tint"; }
  void add(PassContext& pc) override {
    const ResourceId rt0 = pc.gbuffer[0];
    const VkImageView view = pc.gbuffer_views[0];
    const uint32_t w = pc.width, h = pc.height;
    pc.graph.add_pass(
        name(), [&](PassBuilder& b) { b.use(rt0, use::color_blend); },
        [this, view, w, h](VkCommandBuffer cmd) {
          VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
          a.imageView = view;
          a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
          a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
          a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
          VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
          ri.renderArea = {{0, 0}, {w, h}};
          ri.layerCount = 1;
          ri.colorAttachmentCount = 1;
          ri.pColorAttachments = &a;
          vkCmdBeginRendering(cmd, &ri);
          VkViewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
          VkRect2D scissor{{0, 0}, {w, h}};
          vkCmdSetViewport(cmd, 0, 1, &vp);
          vkCmdSetScissor(cmd, 0, 1, &scissor);
          const float constants[4] = {tint_.r, tint_.g, tint_.b, 1.0f};
          vkCmdSetBlendConstants(cmd, constants);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
          vkCmdDraw(cmd, 3, 1, 0, 0);
          vkCmdEndRendering(cmd);
        });
  }

 private:
  glm::vec3 tint_;
  OwnedPipelineLayout layout_;
  OwnedPipeline pipeline_;
};

using FrameGraphRender = testing::VulkanTest;

TEST_F(FrameGraphRender, APassAddedFromOutsideRunsBeforeTheOutputAndChangesTheImage) {
  PipelineCache cache(context(), "");
  constexpr uint32_t kW = 96, kH = 64;
  RendererDesc desc;
  desc.width = kW;
  desc.height = kH;
  SceneAsset asset;
  MaterialAsset grey;
  grey.base_color = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  add_box(asset, glm::vec3(0.5f), glm::mat4(1.0f), add_material(asset, grey));
  FrameDescription f;
  f.view = frame_bounds(glm::vec3(-1.0f), glm::vec3(1.0f), glm::vec3(0.3f, 0.4f, 1.0f), 0.8f, float(kW) / kH);
  f.ambient = glm::vec3(0.5f);
  f.background = glm::vec3(0.2f);

  DeferredRenderer plain(context(), cache, desc);
  const auto scene = plain.upload(asset);
  append_asset_draws(asset, glm::mat4(1.0f), f.opaque);
  plain.render(f, *scene);
  const HostImage before = plain.read_output();

  DeferredRenderer tinted(context(), cache, desc);
  tinted.add_pass(std::make_unique<TintPass>(context(), cache, VK_FORMAT_R8G8B8A8_SRGB, glm::vec3(1.0f, 0.0f, 0.0f)));
  const auto tinted_scene = tinted.upload(asset);
  const FrameStats stats = tinted.render(f, *tinted_scene);
  const HostImage after = tinted.read_output();

  // Listed, recorded and timed like a built-in pass, between the lighting and the output.
  ASSERT_NE(stats.pass("tint"), nullptr);
  EXPECT_TRUE(stats.pass("tint")->recorded);
  std::size_t tint_at = 0, output_at = 0;
  for (std::size_t i = 0; i < stats.passes.size(); ++i) {
    if (stats.passes[i].name == "tint") tint_at = i;
    if (stats.passes[i].name == "output") output_at = i;
  }
  EXPECT_LT(tint_at, output_at);
  // Red kept, green and blue gone, wherever the box (or the background) was.
  std::size_t changed = 0;
  for (std::size_t p = 0; p < std::size_t(kW) * kH; ++p) {
    EXPECT_EQ(after.pixels[4 * p + 0], before.pixels[4 * p + 0]) << p;
    EXPECT_EQ(std::to_integer<int>(after.pixels[4 * p + 1]), 0) << p;
    EXPECT_EQ(std::to_integer<int>(after.pixels[4 * p + 2]), 0) << p;
    changed += std::to_integer<int>(before.pixels[4 * p + 1]) != 0 ? 1 : 0;
  }
  EXPECT_GT(changed, std::size_t(kW) * kH / 2);
  // The graph shows it.
  EXPECT_NE(tinted.frame_graph_dot().find("label=\"tint\""), std::string::npos);
}

}  // namespace
}  // namespace halogen::render
