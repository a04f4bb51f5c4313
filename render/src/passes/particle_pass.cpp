// See particle_pass.h.
#include "passes/particle_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "halogen/render/error.h"
#include "halogen/render/particles.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

constexpr VkFormat kParticleDepthFormat = VK_FORMAT_R32_SFLOAT;
constexpr VkFormat kParticleLightFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
// The upsample blends bilinearly where the four texels' depths are within this fraction of the
// pixel's view depth, and takes the nearest in depth elsewhere.
constexpr float kUpsampleDepthTolerance = 0.1f;

VkPipelineColorBlendAttachmentState blend(VkBlendFactor src, VkBlendFactor dst, VkBlendFactor src_alpha,
                                          VkBlendFactor dst_alpha) {
  VkPipelineColorBlendAttachmentState b{};
  b.blendEnable = VK_TRUE;
  b.srcColorBlendFactor = src;
  b.dstColorBlendFactor = dst;
  b.colorBlendOp = VK_BLEND_OP_ADD;
  b.srcAlphaBlendFactor = src_alpha;
  b.dstAlphaBlendFactor = dst_alpha;
  b.alphaBlendOp = VK_BLEND_OP_ADD;
  b.colorWriteMask = 0xF;
  return b;
}
// Over RT0, premultiplied: rgb' = src + rgb (1 - a); RT0's alpha (the decals' intensity) kept.
const VkPipelineColorBlendAttachmentState kOverRt0 =
    blend(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA, VK_BLEND_FACTOR_ZERO, VK_BLEND_FACTOR_ONE);
// Into the low-resolution target: the same for light, and its alpha the product of (1 - a).
const VkPipelineColorBlendAttachmentState kIntoLowRes = blend(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA,
                                                              VK_BLEND_FACTOR_ZERO, VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA);
// The composite: rgb' = light + rgb x transmittance; RT0's alpha kept.
const VkPipelineColorBlendAttachmentState kComposite =
    blend(VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_SRC_ALPHA, VK_BLEND_FACTOR_ZERO, VK_BLEND_FACTOR_ONE);

// Rendering into `view` (w x h) inside `area` only: its render area and scissor.
void begin_color(VkCommandBuffer cmd, VkImageView view, uint32_t w, uint32_t h, const VkRect2D& area,
                 VkAttachmentLoadOp load, VkClearColorValue clear = {}) {
  const VkRenderingAttachmentInfo a = color_attachment(view, load, clear);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = area;
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &a;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, w, h);
  vkCmdSetScissor(cmd, 0, 1, &area);
}

// The screen rectangle (pixels of a w x h target) that holds every batch's bounds, padded by
// `pad` pixels; the whole target when a batch has no bounds or reaches behind the eye.
VkRect2D particle_rect(const FrameDescription& frame, uint32_t w, uint32_t h, int pad) {
  const VkRect2D whole{{0, 0}, {w, h}};
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const ParticleBatch& b : frame.particles) {
    if (!(b.bounds_min.x <= b.bounds_max.x)) return whole;
    for (int c = 0; c < 8; ++c) {
      const glm::vec3 corner((c & 1) ? b.bounds_max.x : b.bounds_min.x, (c & 2) ? b.bounds_max.y : b.bounds_min.y,
                             (c & 4) ? b.bounds_max.z : b.bounds_min.z);
      const glm::vec4 clip = view_proj * glm::vec4(corner, 1.0f);
      if (!(clip.w > 1e-4f)) return whole;
      const glm::vec2 ndc = glm::vec2(clip) / clip.w;
      lo = glm::min(lo, ndc);
      hi = glm::max(hi, ndc);
    }
  }
  const auto x0 = std::clamp(int(std::floor((lo.x * 0.5f + 0.5f) * float(w))) - pad, 0, int(w));
  const auto y0 = std::clamp(int(std::floor((lo.y * 0.5f + 0.5f) * float(h))) - pad, 0, int(h));
  const auto x1 = std::clamp(int(std::ceil((hi.x * 0.5f + 0.5f) * float(w))) + pad, 0, int(w));
  const auto y1 = std::clamp(int(std::ceil((hi.y * 0.5f + 0.5f) * float(h))) + pad, 0, int(h));
  if (x1 <= x0 || y1 <= y0) return VkRect2D{{0, 0}, {1, 1}};  // off screen: one pixel, nothing drawn there
  return VkRect2D{{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
}

}  // namespace

ParticlePass::ParticlePass(Core& core) : core_(core) {
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  layout_ = make_set_layout(core_.ctx, {{HALOGEN_BINDING_PARTICLE_ATLAS, t, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                        {HALOGEN_BINDING_PARTICLE_DEPTH, t, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                        {HALOGEN_BINDING_PARTICLE_LIGHT, t, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  pipeline_layout_ = make_pipeline_layout(core_.ctx, {core_.frame_layout, core_.gbuffer_layout, layout_},
                                          sizeof(shader::ParticleData));
  // Its own pool: the full-size set and one per low-resolution size, made once.
  const VkDescriptorPoolSize size{t, 3 * 3};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = 3;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  VkDescriptorPool pool;
  HALOGEN_VK(vkCreateDescriptorPool(core_.ctx.device(), &pi, nullptr, &pool));
  pool_ = OwnedDescriptorPool(core_.ctx.device(), pool);
  auto allocate = [&] {
    VkDescriptorSetAllocateInfo a{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    a.descriptorPool = pool_;
    a.descriptorSetCount = 1;
    const VkDescriptorSetLayout l = layout_;
    a.pSetLayouts = &l;
    VkDescriptorSet set;
    HALOGEN_VK(vkAllocateDescriptorSets(core_.ctx.device(), &a, &set));
    return set;
  };
  full_set_ = allocate();
  for (LowRes& l : low_) l.set = allocate();

  const HostImage atlas = make_particle_atlas();
  ImageDesc d;
  d.width = atlas.width;
  d.height = atlas.height;
  d.mip_levels = mip_count(kParticleSpriteSize, kParticleSpriteSize);  // a frame's own chain: no level mixes two frames
  d.format = VK_FORMAT_R8G8B8A8_SRGB;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  atlas_ = Image(core_.ctx, d);
  upload_image(core_.ctx, atlas_, atlas.pixels);
  atlas_sampler_ = make_sampler(core_.ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, true);
  // Every binding of every set names an image: the atlas stands in for the low-resolution
  // targets until they exist (lavapipe reads a bound set's every descriptor, used or not).
  for (VkDescriptorSet set : {full_set_, low_[0].set, low_[1].set})
    for (uint32_t binding :
         {HALOGEN_BINDING_PARTICLE_ATLAS, HALOGEN_BINDING_PARTICLE_DEPTH, HALOGEN_BINDING_PARTICLE_LIGHT})
      core_.write_image_descriptor(set, binding, t, atlas_sampler_, atlas_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void ParticlePass::prepare(const FrameDescription& frame, const RendererSettings& settings) {
  const uint32_t s = settings.particle_resolution;
  if (s != 1 && s != 2 && s != 4)
    throw Error("renderer settings: particle_resolution is " + std::to_string(s) +
                "; it must be 1 (full size), 2 (half) or 4 (quarter)");
  scale_ = s;
  if (frame.particles.empty()) return;
  PerFrameData& pf = *per_frame_;
  const VkDeviceSize bytes = frame.particle_vertices.size() * sizeof(ParticleVertex);
  if (bytes > pf.vertex_capacity) {
    pf.vertex_capacity = std::max(bytes, 2 * pf.vertex_capacity);
    pf.vertices = Buffer(core_.ctx, pf.vertex_capacity, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
  }
  std::memcpy(pf.vertices.mapped(), frame.particle_vertices.data(), bytes);
  const auto quads = static_cast<uint32_t>(frame.particle_vertices.size() / 4);
  if (quads > pf.index_quads) {
    pf.index_quads = std::max({quads, 2 * pf.index_quads, 256u});
    std::vector<uint32_t> indices;
    append_particle_indices(indices, 0, pf.index_quads);
    pf.indices = Buffer(core_.ctx, indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
    std::memcpy(pf.indices.mapped(), indices.data(), indices.size() * sizeof(uint32_t));
  }
  if (scale_ > 1 && !low(scale_).depth) make_low_res(low(scale_), scale_);
  if (scale_ > 1) {  // the low-resolution passes work inside the particles' rectangle only
    rect_ = particle_rect(frame, core_.frame.w, core_.frame.h, 2);
    const LowRes& l = low(scale_);
    low_rect_ = particle_rect(frame, l.w, l.h, 2);
  }
}

void ParticlePass::make_low_res(LowRes& l, uint32_t scale) {
  // A new image beside the old ones: nothing a frame in flight names is destroyed.
  l.w = std::max(1u, (core_.frame.w + scale - 1) / scale);
  l.h = std::max(1u, (core_.frame.h + scale - 1) / scale);
  ImageDesc d;
  d.width = l.w;
  d.height = l.h;
  d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  d.format = kParticleDepthFormat;
  l.depth = Image(core_.ctx, d);
  d.format = kParticleLightFormat;
  l.light = Image(core_.ctx, d);
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  constexpr VkImageLayout read = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  core_.write_image_descriptor(l.set, HALOGEN_BINDING_PARTICLE_DEPTH, t, core_.point_sampler, l.depth.view(), read);
  core_.write_image_descriptor(l.set, HALOGEN_BINDING_PARTICLE_LIGHT, t, core_.point_sampler, l.light.view(), read);
}

void ParticlePass::drop_targets() {
  for (LowRes& l : low_) {
    l.depth = Image();
    l.light = Image();
  }
}

void ParticlePass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  const bool work = !f.desc->particles.empty();
  if (scale_ == 1 || !work) {
    pc.graph.add_pass(
        name(),
        [&](PassBuilder& b) {
          b.use(f.gbuffer[0], use::color_blend);
          b.use(f.depth, use::depth_read_stencil_write);
          // Soft edges read the depth: multisampled, its 1x resolve (sample 0).
          if (f.resolved_depth != f.depth) b.use(f.resolved_depth, use::depth_sampled);
          b.has_work(work, "no particles");
        },
        [this](VkCommandBuffer cmd) { record(cmd, 1); });
    return;
  }
  const uint32_t s = scale_;
  LowRes& l = low(s);
  const ResourceUse discard{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE};
  const ResourceId depth = pc.graph.import_image("particle depth", l.depth.handle(), VK_IMAGE_ASPECT_COLOR_BIT, discard);
  const ResourceId light = pc.graph.import_image("particle light", l.light.handle(), VK_IMAGE_ASPECT_COLOR_BIT, discard);
  pc.graph.add_pass(
      "particle_depth",
      [&](PassBuilder& b) {
        b.use(f.resolved_depth, use::depth_sampled);
        b.use(depth, use::color_write);
      },
      [this, s](VkCommandBuffer cmd) { record_depth(cmd, s); });
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.use(depth, use::sampled);
        b.use(light, use::color_write);
      },
      [this, s](VkCommandBuffer cmd) { record(cmd, s); });
  pc.graph.add_pass(
      "particle_composite",
      [&](PassBuilder& b) {
        b.use(light, use::sampled);
        b.use(depth, use::sampled);
        b.use(f.resolved_depth, use::depth_sampled);
        b.use(f.gbuffer[0], use::color_blend);
      },
      [this, s](VkCommandBuffer cmd) { record_composite(cmd, s); });
}

VkPipeline ParticlePass::fullscreen(OwnedPipeline& pso, const char* fragment, VkFormat format,
                                    const VkPipelineColorBlendAttachmentState* blend_state, VkSampleCountFlagBits samples) {
  if (pso) return pso;
  GraphicsPipelineDesc d;
  d.samples = samples;
  d.layout = pipeline_layout_;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = fragment;
  d.color_formats = {format};
  if (blend_state) d.blend = {*blend_state};
  d.cull = VK_CULL_MODE_NONE;
  pso = core_.make_pipeline(d);
  return pso;
}

void ParticlePass::record(VkCommandBuffer cmd, uint32_t scale) {
  const FrameState& f = core_.frame;
  const FrameDescription& frame = *f.desc;
  OwnedPipeline& pso = scale == 1 ? full_pipeline_ : low_pipeline_;
  if (!pso) {
    GraphicsPipelineDesc d;
    d.layout = pipeline_layout_;
    d.vertex_shader = "particle.vert";
    d.fragment_shader = scale == 1 ? "particle.frag" : "particle_low.frag";
    d.vertex_bindings = {{0, sizeof(ParticleVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    d.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(ParticleVertex, position)},
                           {1, 0, VK_FORMAT_R32_UINT, offsetof(ParticleVertex, uv)},
                           {2, 0, VK_FORMAT_R32G32_UINT, offsetof(ParticleVertex, color)}};
    d.cull = VK_CULL_MODE_NONE;
    if (scale == 1) {
      d.samples = core_.sample_bits;
      d.color_formats = {core_.accumulation_format};
      d.blend = {kOverRt0};
      d.depth_format = d.stencil_format = core_.depth_format;
      d.depth_test = true;  // against the world's range; the weapon, nearer, hides every particle
      d.depth_write = false;
    } else {
      d.color_formats = {kParticleLightFormat};
      d.blend = {kIntoLowRes};
    }
    pso = core_.make_pipeline(d);
  }
  VkDescriptorSet set2 = full_set_;
  if (scale == 1) {
    const VkRenderingAttachmentInfo stencil = core_.depth_read();  // untouched: no stencil test
    core_.begin_rt0_pass(cmd, &stencil);
    set_viewport(cmd, f.w, f.h, DepthRange::world, core_.reversed_z);
  } else {
    const LowRes& l = low(scale);
    begin_color(cmd, l.light.view(), l.w, l.h, low_rect_, VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 1.0f}});
    set2 = l.set;
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
  const std::array<VkDescriptorSet, 3> sets = {core_.frame_set(), core_.resolved_set(), set2};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 3, sets.data(), 0, nullptr);
  const PerFrameData& pf = *per_frame_;
  const VkBuffer vb = pf.vertices.handle();
  const VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, pf.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
  for (const ParticleBatch& batch : frame.particles) {
    shader::ParticleData push{};
    push.params = glm::vec4(batch.softness, float(scale), kUpsampleDepthTolerance, 0.0f);
    vkCmdPushConstants(cmd, pipeline_layout_, kVertexFragment, 0, sizeof push, &push);
    vkCmdDrawIndexed(cmd, 6 * batch.quad_count, 1, 6 * batch.first_quad, 0, 0);
    f.stats->particle_draws += 1;
    f.stats->particle_quads += batch.quad_count;
  }
  f.stats->particle_scale = scale;
  vkCmdEndRendering(cmd);
}

void ParticlePass::record_depth(VkCommandBuffer cmd, uint32_t scale) {
  const LowRes& l = low(scale);
  begin_color(cmd, l.depth.view(), l.w, l.h, low_rect_, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  draw_fullscreen(cmd, fullscreen(depth_pipeline_, "particle_depth.frag", kParticleDepthFormat, nullptr), scale);
}

void ParticlePass::record_composite(VkCommandBuffer cmd, uint32_t scale) {
  const FrameState& f = core_.frame;
  begin_color(cmd, core_.gbuffer[0].view(), f.w, f.h, rect_, VK_ATTACHMENT_LOAD_OP_LOAD);
  draw_fullscreen(cmd,
                  fullscreen(composite_pipeline_, "particle_composite.frag", core_.accumulation_format, &kComposite,
                             core_.sample_bits),
                  scale);
}

void ParticlePass::draw_fullscreen(VkCommandBuffer cmd, VkPipeline pso, uint32_t scale) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
  const std::array<VkDescriptorSet, 3> sets = {core_.frame_set(), core_.resolved_set(), low(scale).set};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 3, sets.data(), 0, nullptr);
  shader::ParticleData push{};
  push.params = glm::vec4(0.0f, float(scale), kUpsampleDepthTolerance, 0.0f);
  vkCmdPushConstants(cmd, pipeline_layout_, kVertexFragment, 0, sizeof push, &push);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
