// See post_pass.h. The pass order, what each declares to the graph, and how each records.
#include "passes/post_pass.h"

#include <cstring>
#include <string>
#include <tuple>
#include <utility>

#include "halogen/render/error.h"
#include "halogen/render/shared/post_encoding.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

constexpr VkFormat kBloomFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kLutFormat = VK_FORMAT_R8G8B8A8_UNORM;
// Between frames every post image stays sampled (the descriptor sets name them so); a frame's
// first use waits for every earlier command of the queue (the previous frame's reads).
const ResourceUse kKeptSampled{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                               VK_ACCESS_2_NONE};
const ResourceUse kCopyInto{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT};

glm::uvec2 bloom_size(uint32_t w, uint32_t h, uint32_t level) {
  return {std::max(1u, w >> (level + 1)), std::max(1u, h >> (level + 1))};
}

// The post pipeline's effects and target (the specialization constants), and bit 10 its shader:
// post_ms.frag, the resolve after the tone map.
uint32_t post_key(const PostProcess& p, bool blur, bool dof, bool dof_near, bool external, bool after_tone_map) {
  return uint32_t(p.tone) | (p.bloom.enabled ? 4u : 0u) | (p.color.enabled ? 8u : 0u) | (p.grain.enabled ? 16u : 0u) |
         (blur ? 32u : 0u) | (dof ? 64u : 0u) | (p.lens.enabled ? 128u : 0u) | (external ? 256u : 0u) |
         (dof_near ? 512u : 0u) | (after_tone_map ? 1024u : 0u);
}

ImageDesc tile_desc(uint32_t w, uint32_t h, uint32_t tile) {
  ImageDesc d;
  d.width = (w + tile - 1) / tile;
  d.height = (h + tile - 1) / tile;
  d.format = VK_FORMAT_R16G16_SFLOAT;
  d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  return d;
}

// Whether depth of field's in-focus band leaves part of the frame's visible depth out: the
// view's near plane (the weapon's, when one is drawn) to its far plane.
bool dof_blurs(const FrameDescription& f) {
  const DepthOfField& d = f.post.dof;
  const float near_edge = d.focus_distance - 0.5f * d.focus_range, far_edge = d.focus_distance + 0.5f * d.focus_range;
  const float visible_near = f.weapon.empty() ? f.view.znear : std::min(f.view.znear, kWeaponNear);
  return near_edge > visible_near || far_edge < f.view.zfar;
}

// Whether anything in the frame has motion: the camera (or the weapon's projection) since last
// frame, a draw's matrix, a skinned vertex. A frame without any has zero motion vectors.
bool frame_moves(const FrameDescription& f) {
  const View& v = f.view;
  if (v.prev_view_proj != v.proj * v.view) return true;
  if (!f.weapon.empty() && v.prev_weapon_view_proj != v.weapon_proj * v.view) return true;
  for (const std::vector<DrawPart>* list : {&f.opaque, &f.weapon})
    for (const DrawPart& part : *list)
      if (part.prev_world != part.world) return true;
  for (std::size_t i = 0; i < f.skinned_prev_positions.size(); ++i)
    if (f.skinned_prev_positions[i] != f.skinned_vertices[i].position) return true;
  return false;
}

void to_sampled(const Context& ctx, std::initializer_list<const Image*> images) {
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    for (const Image* image : images)
      image_barrier(cmd, image->handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
}

}  // namespace

PostPass::PostPass(Core& core) : core_(core), slots_(core.slot) {
  // Sets: the bloom's down and up sources, one post set per slot (8 images), the neighbour
  // tiles', the motion blur's (2), the blurred image's, and the DoF gather's, tiles' and dilated tiles'.
  constexpr uint32_t kSets = 2 * kMaxBloomLevels + kMaxFramesInFlight + 6;
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2 * kMaxBloomLevels + 8 * kMaxFramesInFlight + 7};
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = kSets;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  VkDescriptorPool pool;
  HALOGEN_VK(vkCreateDescriptorPool(core.ctx.device(), &pi, nullptr, &pool));
  pool_ = OwnedDescriptorPool(core.ctx.device(), pool);
  linear_sampler_ = make_sampler(core.ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, false);

  constexpr VkDescriptorType kSampler = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  constexpr VkShaderStageFlags kFrag = VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorSetLayoutBinding post_bindings[] = {{HALOGEN_BINDING_POST_ACCUMULATION, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_BLOOM, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_LUT_NEAR, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_LUT_FAR, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_BLURRED, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_DOF, kSampler, 1, kFrag, nullptr},
                                                        {HALOGEN_BINDING_POST_DOF_NEAR, kSampler, 1, kFrag, nullptr},
                                                        // multisampled only: RT0's samples
                                                        {HALOGEN_BINDING_POST_ACCUMULATION_MS, kSampler, 1, kFrag, nullptr}};
  post_layout_ = make_set_layout(core.ctx, post_bindings, core.multisampled() ? 8 : 7);
  motion_blur_set_layout_ = make_set_layout(core.ctx, {{HALOGEN_BINDING_MOTION_BLUR_SOURCE, kSampler, 1, kFrag, nullptr},
                                                       {HALOGEN_BINDING_MOTION_BLUR_TILES, kSampler, 1, kFrag, nullptr}});
  bloom_layout_ = make_set_layout(core.ctx, {{HALOGEN_BINDING_BLOOM_SOURCE, kSampler, 1, kFrag, nullptr}});
  post_pipeline_layout_ = make_pipeline_layout(core.ctx, {core.frame_layout, core.gbuffer_layout, post_layout_},
                                               sizeof(shader::PostData));
  bloom_pipeline_layout_ =
      make_pipeline_layout(core.ctx, {core.frame_layout, bloom_layout_}, sizeof(shader::BloomData));
  motion_tiles_layout_ =
      make_pipeline_layout(core.ctx, {core.frame_layout, core.gbuffer_layout}, sizeof(shader::BloomData));
  static_assert(sizeof(shader::DofData) == sizeof(shader::BloomData));  // the gather uses the bloom's layout
  dof_prepare_layout_ = make_pipeline_layout(core.ctx, {core.frame_layout, core.gbuffer_layout, bloom_layout_},
                                             sizeof(shader::DofData));
  dof_gather_layout_ =
      make_pipeline_layout(core.ctx, {core.frame_layout, bloom_layout_, bloom_layout_}, sizeof(shader::DofData));
  motion_blur_layout_ = make_pipeline_layout(core.ctx, {core.frame_layout, core.gbuffer_layout, motion_blur_set_layout_},
                                             sizeof(shader::MotionBlurData));

  auto allocate = [&](VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo a{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    a.descriptorPool = pool_;
    a.descriptorSetCount = 1;
    a.pSetLayouts = &layout;
    VkDescriptorSet set;
    HALOGEN_VK(vkAllocateDescriptorSets(core.ctx.device(), &a, &set));
    return set;
  };
  for (uint32_t i = 0; i < kMaxBloomLevels; ++i) {
    down_sets_[i] = allocate(bloom_layout_);
    up_sets_[i] = allocate(bloom_layout_);
  }
  neighbors_set_ = allocate(bloom_layout_);
  dof_gather_set_ = allocate(bloom_layout_);
  motion_blur_set_ = allocate(motion_blur_set_layout_);
  blurred_set_ = allocate(bloom_layout_);
  dof_tiles_set_ = allocate(bloom_layout_);
  dof_dilated_set_ = allocate(bloom_layout_);
  core.for_each_slot([&] {
    slots_->set = allocate(post_layout_);
    make_luts(*slots_, kMinLutSize);  // every binding valid before the first frame asks for a size
  });
}

void PostPass::make_luts(Slot& slot, uint32_t size) {
  ImageDesc d;
  d.width = d.height = d.depth = size;
  d.format = kLutFormat;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  slot.near_lut = Image(core_.ctx, d);
  slot.far_lut = Image(core_.ctx, d);
  slot.staging = Buffer(core_.ctx, VkDeviceSize(2) * size * size * size * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  slot.lut_size = size;
  to_sampled(core_.ctx, {&slot.near_lut, &slot.far_lut});
  write_slot_set(slot);
}

void PostPass::write_slot_set(Slot& slot) {
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  constexpr VkImageLayout read = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  if (core_.resolved(0))
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_ACCUMULATION, t, core_.point_sampler,
                                 core_.resolved(0).view(), read);
  if (core_.multisampled() && core_.gbuffer[0])  // RT0's samples, for the resolve after the tone map
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_ACCUMULATION_MS, t, core_.point_sampler,
                                 core_.gbuffer[0].view(), read);
  if (bloom_[0])
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_BLOOM, t, linear_sampler_, bloom_[0].view(), read);
  core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_LUT_NEAR, t, linear_sampler_, slot.near_lut.view(), read);
  core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_LUT_FAR, t, linear_sampler_, slot.far_lut.view(), read);
  if (blurred_)
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_BLURRED, t, core_.point_sampler, blurred_.view(), read);
  if (dof_blur_)
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_DOF, t, linear_sampler_, dof_blur_.view(), read);
  if (dof_near_)
    core_.write_image_descriptor(slot.set, HALOGEN_BINDING_POST_DOF_NEAR, t, linear_sampler_, dof_near_.view(), read);
}

void PostPass::create_targets(uint32_t w, uint32_t h) {
  for (uint32_t i = 0; i < kMaxBloomLevels; ++i) {
    const glm::uvec2 s = bloom_size(w, h, i);
    ImageDesc d;
    d.width = s.x;
    d.height = s.y;
    d.format = kBloomFormat;
    d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    bloom_[i] = Image(core_.ctx, d);
  }
  const ImageDesc td = tile_desc(w, h, encoding::kMotionTile);
  motion_tiles_ = Image(core_.ctx, td);
  motion_neighbors_ = Image(core_.ctx, td);
  ImageDesc fd = bloom_[0].desc();  // RGBA16F, attachment and sampled
  fd.width = w;
  fd.height = h;
  blurred_ = Image(core_.ctx, fd);
  ImageDesc hd = bloom_[0].desc();  // half size
  dof_half_ = Image(core_.ctx, hd);
  dof_blur_ = Image(core_.ctx, hd);
  dof_near_ = Image(core_.ctx, hd);
  const ImageDesc dd = tile_desc(hd.width, hd.height, encoding::kDofTile);
  dof_tiles_ = Image(core_.ctx, dd);
  dof_dilated_ = Image(core_.ctx, dd);
  to_sampled(core_.ctx, {&bloom_[0], &bloom_[1], &bloom_[2], &bloom_[3], &bloom_[4], &bloom_[5], &motion_tiles_,
                         &motion_neighbors_, &blurred_, &dof_half_, &dof_blur_, &dof_near_, &dof_tiles_, &dof_dilated_});
  static_assert(kMaxBloomLevels == 6);
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  constexpr VkImageLayout read = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  for (uint32_t i = 0; i < kMaxBloomLevels; ++i) {
    const VkImageView source = i == 0 ? core_.resolved(0).view() : bloom_[i - 1].view();
    core_.write_image_descriptor(down_sets_[i], HALOGEN_BINDING_BLOOM_SOURCE, t, linear_sampler_, source, read);
    if (i + 1 < kMaxBloomLevels)
      core_.write_image_descriptor(up_sets_[i], HALOGEN_BINDING_BLOOM_SOURCE, t, linear_sampler_, bloom_[i + 1].view(),
                                   read);
  }
  core_.write_image_descriptor(neighbors_set_, HALOGEN_BINDING_BLOOM_SOURCE, t, core_.point_sampler,
                               motion_tiles_.view(), read);
  core_.write_image_descriptor(dof_gather_set_, HALOGEN_BINDING_BLOOM_SOURCE, t, linear_sampler_, dof_half_.view(), read);
  core_.write_image_descriptor(motion_blur_set_, HALOGEN_BINDING_MOTION_BLUR_SOURCE, t, core_.point_sampler,
                               core_.resolved(0).view(), read);
  core_.write_image_descriptor(motion_blur_set_, HALOGEN_BINDING_MOTION_BLUR_TILES, t, core_.point_sampler,
                               motion_neighbors_.view(), read);
  core_.write_image_descriptor(blurred_set_, HALOGEN_BINDING_BLOOM_SOURCE, t, linear_sampler_, blurred_.view(), read);
  core_.write_image_descriptor(dof_tiles_set_, HALOGEN_BINDING_BLOOM_SOURCE, t, core_.point_sampler, dof_tiles_.view(),
                               read);
  core_.write_image_descriptor(dof_dilated_set_, HALOGEN_BINDING_BLOOM_SOURCE, t, core_.point_sampler,
                               dof_dilated_.view(), read);
  core_.for_each_slot([&] { write_slot_set(*slots_); });
}

void PostPass::prepare(const FrameDescription& frame, const RendererSettings& settings) {
  const PostProcess& p = frame.post;
  validate_post(p, "frame description");
  if (settings.motion_blur_samples < 1 || settings.motion_blur_samples > 64)
    throw Error("renderer settings: motion_blur_samples is " + std::to_string(settings.motion_blur_samples) +
                ", expected 1..64");
  if (settings.dof_taps < 1 || settings.dof_taps > 128)
    throw Error("renderer settings: dof_taps is " + std::to_string(settings.dof_taps) + ", expected 1..128");
  motion_samples_ = settings.motion_blur_samples;
  dof_taps_ = settings.dof_taps;
  const bool final_image = settings.view == GBufferView::final_image;
  blur_ = final_image && p.motion_blur.enabled && frame_moves(frame);
  // Motion blur with nothing moving changes no pixel: without another effect the output pass draws.
  dof_ = final_image && p.dof.enabled && dof_blurs(frame);
  near_field_ = dof_ && settings.dof_near_field;
  // Motion blur with nothing moving, or depth of field with everything in focus, changes no
  // pixel: without another effect the output pass draws.
  const bool others = p.exposure != 1.0f || p.tone != ToneCurve::clamp || p.bloom.enabled || p.color.enabled ||
                      p.grain.enabled || p.lens.enabled;
  active_ = final_image && (others || blur_ || dof_);
  core_.frame.post_writes_display = active_;
  if (!active_) return;
  key_ = post_key(p, blur_, dof_, near_field_, !core_.frame.offscreen, core_.resolves_after_tone_map());
  if (!p.color.enabled) return;
  const ColorCorrection& c = p.color;
  const std::size_t texels = std::size_t(c.lut_size) * c.lut_size * c.lut_size;
  if (c.near_lut.size() != texels || c.far_lut.size() != texels)
    throw Error("frame description: post.color has LUTs of " + std::to_string(c.near_lut.size()) + " and " +
                std::to_string(c.far_lut.size()) + " texels, lut_size " + std::to_string(c.lut_size) + " needs " +
                std::to_string(texels) + " each (bake_color_luts, or extraction's LUT job, fills them)");
  Slot& slot = *slots_;
  if (slot.lut_size != c.lut_size) make_luts(slot, c.lut_size);  // this slot's previous frame has finished
  auto* staging = static_cast<uint32_t*>(slot.staging.mapped());
  std::memcpy(staging, c.near_lut.data(), texels * 4);
  std::memcpy(staging + texels, c.far_lut.data(), texels * 4);
}

VkPipeline PostPass::post_pipeline(bool external) {
  OwnedPipeline& pso = post_pipelines_[key_];
  if (pso) return pso;
  GraphicsPipelineDesc d;
  d.layout = post_pipeline_layout_;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = (key_ & 1024u) ? "post_ms.frag" : "post.frag";
  d.color_formats = {external ? core_.desc.external_format : kOutputFormat};
  d.cull = VK_CULL_MODE_NONE;
  d.specialization = {0u,           key_ & 3u,          (key_ >> 2) & 1u, (key_ >> 3) & 1u, (key_ >> 4) & 1u,
                      (key_ >> 5) & 1u, (key_ >> 6) & 1u, (key_ >> 7) & 1u, (key_ >> 9) & 1u};
  pso = core_.make_pipeline(d);
  return pso;
}

VkPipeline PostPass::bloom_pipeline(int kind) {
  OwnedPipeline& pso = bloom_pipelines_[kind];
  if (pso) return pso;
  GraphicsPipelineDesc d;
  d.layout = bloom_pipeline_layout_;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = kind == 2 ? "post_bloom_up.frag" : "post_bloom_down.frag";
  d.color_formats = {kBloomFormat};
  d.cull = VK_CULL_MODE_NONE;
  d.specialization = {0u, kind == 0 ? 1u : 0u};
  if (kind == 2) {  // added onto the level's own down-sample
    VkPipelineColorBlendAttachmentState add{};
    add.blendEnable = VK_TRUE;
    add.srcColorBlendFactor = add.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    add.srcAlphaBlendFactor = add.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    add.colorBlendOp = add.alphaBlendOp = VK_BLEND_OP_ADD;
    add.colorWriteMask = 0xF;
    d.blend = {add};
  }
  pso = core_.make_pipeline(d);
  return pso;
}

ResourceId PostPass::keep_image(PassContext& pc, const char* label, const Image& image) {
  const ResourceId id = pc.graph.import_image(label, image.handle(), VK_IMAGE_ASPECT_COLOR_BIT, kKeptSampled);
  pc.graph.keep(id, use::sampled);
  return id;
}

ResourceId PostPass::add_motion_blur(PassContext& pc) {
  const FrameState& f = core_.frame;
  const ResourceId tiles = keep_image(pc, "motion tiles", motion_tiles_);
  const ResourceId neighbors = keep_image(pc, "motion neighbours", motion_neighbors_);
  const ResourceId blurred = keep_image(pc, "motion blurred", blurred_);
  pc.graph.add_pass(
      "motion_tiles", [&](PassBuilder& b) { b.use(f.resolved[2], use::sampled).use(tiles, use::color_write); },
      [this](VkCommandBuffer cmd) { record_motion(cmd, false); });
  pc.graph.add_pass(
      "motion_neighbors", [&](PassBuilder& b) { b.use(tiles, use::sampled).use(neighbors, use::color_write); },
      [this](VkCommandBuffer cmd) { record_motion(cmd, true); });
  pc.graph.add_pass(
      "motion_blur",
      [&](PassBuilder& b) {
        // The lighting set names every G-buffer target and depth: all in their sampled layouts.
        for (ResourceId rt : f.resolved) b.use(rt, use::sampled);
        b.use(f.resolved_depth, use::depth_sampled).use(neighbors, use::sampled).use(blurred, use::color_write);
      },
      [this](VkCommandBuffer cmd) { record_motion_blur(cmd); });
  return blurred;
}

std::pair<ResourceId, ResourceId> PostPass::add_dof(PassContext& pc, ResourceId source) {
  const FrameState& f = core_.frame;
  const ResourceId dof_half = keep_image(pc, "dof half", dof_half_);
  const ResourceId dof_blur = keep_image(pc, "dof blur", dof_blur_);
  const ResourceId dof_near = keep_image(pc, "dof near", dof_near_);
  pc.graph.add_pass(
      "dof_prepare",
      [&](PassBuilder& b) { b.use(source, use::sampled).use(f.resolved_depth, use::depth_sampled).use(dof_half, use::color_write); },
      [this](VkCommandBuffer cmd) { record_dof(cmd, false); });
  ResourceId dilated = 0;
  if (near_field_) {
    const ResourceId near_tiles = keep_image(pc, "dof near tiles", dof_tiles_);
    dilated = keep_image(pc, "dof near dilated", dof_dilated_);
    pc.graph.add_pass(
        "dof_near_tiles", [&](PassBuilder& b) { b.use(dof_half, use::sampled).use(near_tiles, use::color_write); },
        [this](VkCommandBuffer cmd) { record_dof_tiles(cmd, false); });
    pc.graph.add_pass(
        "dof_near_dilate", [&](PassBuilder& b) { b.use(near_tiles, use::sampled).use(dilated, use::color_write); },
        [this](VkCommandBuffer cmd) { record_dof_tiles(cmd, true); });
  }
  pc.graph.add_pass(
      "dof_gather",
      [&](PassBuilder& b) {
        b.use(dof_half, use::sampled).use(dof_blur, use::color_write).use(dof_near, use::color_write);
        if (dilated) b.use(dilated, use::sampled);
      },
      [this](VkCommandBuffer cmd) { record_dof(cmd, true); });
  return {dof_blur, dof_near};
}

void PostPass::add(PassContext& pc) {
  const FrameState& f = core_.frame;
  const PostProcess& p = f.desc->post;
  const bool grade = active_ && p.color.enabled;
  const bool bloom = active_ && (p.bloom.enabled || p.lens.enabled);  // the lens reflections read the bloom's levels
  const uint32_t levels = bloom ? p.bloom.levels : 0;
  Slot& slot = *slots_;
  ResourceId near_lut = 0, far_lut = 0;
  if (grade) {
    near_lut = pc.graph.import_image("post LUT near", slot.near_lut.handle(), VK_IMAGE_ASPECT_COLOR_BIT, kKeptSampled);
    far_lut = pc.graph.import_image("post LUT far", slot.far_lut.handle(), VK_IMAGE_ASPECT_COLOR_BIT, kKeptSampled);
    pc.graph.keep(near_lut, use::sampled);
    pc.graph.keep(far_lut, use::sampled);
    pc.graph.add_pass(
        "post_lut", [&](PassBuilder& b) { b.use(near_lut, kCopyInto).use(far_lut, kCopyInto); },
        [this, &slot](VkCommandBuffer cmd) {
          const uint32_t n = slot.lut_size;
          VkBufferImageCopy copy{};
          copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          copy.imageExtent = {n, n, n};
          vkCmdCopyBufferToImage(cmd, slot.staging.handle(), slot.near_lut.handle(),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
          copy.bufferOffset = VkDeviceSize(n) * n * n * 4;
          vkCmdCopyBufferToImage(cmd, slot.staging.handle(), slot.far_lut.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                 1, &copy);
        });
  }
  // What the passes after the motion blur read as the frame's light: RT0, or its blurred image.
  const ResourceId source = blur_ ? add_motion_blur(pc) : f.resolved[0];
  ResourceId dof_blur = 0, dof_near = 0;
  if (dof_) std::tie(dof_blur, dof_near) = add_dof(pc, source);
  std::array<ResourceId, kMaxBloomLevels> level{};
  for (uint32_t i = 0; i < levels; ++i) {
    level[i] = pc.graph.import_image("bloom " + std::to_string(i + 1), bloom_[i].handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                                     kKeptSampled);
    pc.graph.keep(level[i], use::sampled);
  }
  for (uint32_t i = 0; i < levels; ++i) {
    const ResourceId from = i == 0 ? source : level[i - 1];
    const glm::uvec2 s = i == 0 ? glm::uvec2(f.w, f.h) : bloom_size(f.w, f.h, i - 1);
    pc.graph.add_pass(
        "bloom_down_" + std::to_string(i + 1),
        [&](PassBuilder& b) { b.use(from, use::sampled).use(level[i], use::color_write); },
        [this, i, s](VkCommandBuffer cmd) {
          record_bloom(cmd, i, i == 0 ? frame_source_set() : down_sets_[i], glm::vec2(s), i == 0 ? 0 : 1);
        });
  }
  for (uint32_t i = levels; i-- > 1;) {  // level i into level i - 1
    const glm::uvec2 s = bloom_size(f.w, f.h, i);
    pc.graph.add_pass(
        "bloom_up_" + std::to_string(i),
        [&](PassBuilder& b) { b.use(level[i], use::sampled).use(level[i - 1], use::color_blend); },
        [this, i, s](VkCommandBuffer cmd) { record_bloom(cmd, i - 1, up_sets_[i - 1], glm::vec2(s), 2); });
  }
  pc.graph.add_pass(
      name(),
      [&](PassBuilder& b) {
        b.has_work(active_, "post-processing off");
        if (!active_) return;
        // Every G-buffer target and depth, as the output pass: the post pipelines name RT2 and
        // depth in every variant, so they must be in their sampled layouts whatever ran before.
        for (ResourceId rt : f.resolved) b.use(rt, use::sampled);
        b.use(f.resolved_depth, use::depth_sampled);
        if (grade) b.use(near_lut, use::sampled).use(far_lut, use::sampled);
        if (blur_) b.use(source, use::sampled);
        if (dof_) b.use(dof_blur, use::sampled).use(dof_near, use::sampled);
        if (bloom) b.use(level[0], use::sampled);
        if (core_.resolves_after_tone_map()) b.use(f.gbuffer[0], use::sampled);
        b.use(f.display, use::color_write);
        b.side_effects();
      },
      [this](VkCommandBuffer cmd) { record_post(cmd); });
}

VkPipeline PostPass::fullscreen_pipeline(OwnedPipeline& pso, VkPipelineLayout layout, const char* fragment,
                                         VkFormat format) {
  if (pso) return pso;
  GraphicsPipelineDesc d;
  d.layout = layout;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = fragment;
  d.color_formats = {format};
  d.cull = VK_CULL_MODE_NONE;
  pso = core_.make_pipeline(d);
  return pso;
}

void PostPass::record_bloom(VkCommandBuffer cmd, uint32_t target, VkDescriptorSet source, glm::vec2 source_size,
                            int kind) {
  const FrameState& f = core_.frame;
  const PostProcess& p = f.desc->post;
  const glm::uvec2 size = bloom_size(f.w, f.h, target);
  begin_color_target(cmd, bloom_[target].view(), size.x, size.y,
               kind == 2 ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bloom_pipeline(kind));
  VkDescriptorSet sets[] = {core_.frame_set(), source};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bloom_pipeline_layout_, 0, 2, sets, 0, nullptr);
  shader::BloomData data{};
  data.source = glm::vec4(1.0f / source_size, 0.0f, 0.0f);
  data.params = glm::vec4(p.exposure, p.bloom.threshold, p.bloom.knee, 0.0f);
  vkCmdPushConstants(cmd, bloom_pipeline_layout_, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

void PostPass::record_motion(VkCommandBuffer cmd, bool neighbors) {
  const FrameState& f = core_.frame;
  const VkPipelineLayout layout = neighbors ? bloom_pipeline_layout_.get() : motion_tiles_layout_.get();
  const VkPipeline pso =
      fullscreen_pipeline(neighbors ? motion_neighbors_pipeline_ : motion_tiles_pipeline_, layout,
                          neighbors ? "post_motion_neighbors.frag" : "post_motion_tiles.frag", VK_FORMAT_R16G16_SFLOAT);
  const Image& target = neighbors ? motion_neighbors_ : motion_tiles_;
  begin_color_target(cmd, target.view(), target.desc().width, target.desc().height, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
  VkDescriptorSet sets[] = {core_.frame_set(), neighbors ? neighbors_set_ : core_.resolved_set()};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 2, sets, 0, nullptr);
  shader::BloomData data{};
  data.params = glm::vec4(f.desc->post.motion_blur.shutter, 0.0f, 0.0f, 0.0f);
  vkCmdPushConstants(cmd, layout, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

void PostPass::record_motion_blur(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const VkPipeline pso =
      fullscreen_pipeline(motion_blur_pipeline_, motion_blur_layout_, "post_motion_blur.frag", kBloomFormat);
  begin_color_target(cmd, blurred_.view(), f.w, f.h, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
  VkDescriptorSet sets[] = {core_.frame_set(), core_.resolved_set(), motion_blur_set_};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, motion_blur_layout_, 0, 3, sets, 0, nullptr);
  const PostProcess& p = f.desc->post;
  shader::MotionBlurData data{};
  data.params = glm::vec4(p.motion_blur.shutter, p.motion_blur.threshold_px, float(motion_samples_), 0.0f);
  data.frame = glm::uvec4(uint32_t(p.frame_index & 0xFFFFFFFFu), 0u, 0u, 0u);
  vkCmdPushConstants(cmd, motion_blur_layout_, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

void PostPass::record_dof_tiles(VkCommandBuffer cmd, bool dilate) {
  const VkPipeline pso = fullscreen_pipeline(dilate ? dof_dilate_pipeline_ : dof_tiles_pipeline_, bloom_pipeline_layout_,
                                             dilate ? "post_dof_dilate.frag" : "post_dof_tiles.frag",
                                             VK_FORMAT_R16G16_SFLOAT);
  const Image& target = dilate ? dof_dilated_ : dof_tiles_;
  begin_color_target(cmd, target.view(), target.desc().width, target.desc().height, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
  VkDescriptorSet sets[] = {core_.frame_set(), dilate ? dof_tiles_set_ : dof_gather_set_};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bloom_pipeline_layout_, 0, 2, sets, 0, nullptr);
  shader::BloomData data{};
  vkCmdPushConstants(cmd, bloom_pipeline_layout_, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

VkPipeline PostPass::dof_gather_pipeline() {
  OwnedPipeline& pso = dof_gather_pipelines_[near_field_ ? 1 : 0];
  if (pso) return pso;
  GraphicsPipelineDesc d;
  d.layout = dof_gather_layout_;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = "post_dof_gather.frag";
  d.color_formats = {kBloomFormat, kBloomFormat};  // the blur, the near field
  d.cull = VK_CULL_MODE_NONE;
  d.specialization = {0u, near_field_ ? 1u : 0u};
  pso = core_.make_pipeline(d);
  return pso;
}

void PostPass::record_dof(VkCommandBuffer cmd, bool gather) {
  const FrameState& f = core_.frame;
  const DepthOfField& d = f.desc->post.dof;
  const VkPipelineLayout layout = gather ? dof_gather_layout_.get() : dof_prepare_layout_.get();
  const uint32_t w = dof_half_.desc().width, h = dof_half_.desc().height;
  if (gather) {
    const std::array<VkRenderingAttachmentInfo, 2> a = {color_attachment(dof_blur_.view(), VK_ATTACHMENT_LOAD_OP_DONT_CARE, {}),
                                                        color_attachment(dof_near_.view(), VK_ATTACHMENT_LOAD_OP_DONT_CARE, {})};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {w, h}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = uint32_t(a.size());
    ri.pColorAttachments = a.data();
    vkCmdBeginRendering(cmd, &ri);
    set_viewport(cmd, w, h);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, dof_gather_pipeline());
    // Without the near field the tiles are not made; the set only has to be valid.
    VkDescriptorSet sets[] = {core_.frame_set(), dof_gather_set_, dof_dilated_set_};
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 3, sets, 0, nullptr);
  } else {
    begin_color_target(cmd, dof_half_.view(), w, h, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                      fullscreen_pipeline(dof_prepare_pipeline_, layout, "post_dof_prepare.frag", kBloomFormat));
    VkDescriptorSet sets[] = {core_.frame_set(), core_.resolved_set(), frame_source_set()};  // bilinear
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 3, sets, 0, nullptr);
  }
  shader::DofData data{};
  data.focus = glm::vec4(d.focus_distance, d.focus_range, d.transition, d.max_radius_px);
  data.params = glm::vec4(f.desc->view.zfar, 1.0f / float(w), 1.0f / float(h), float(dof_taps_));
  vkCmdPushConstants(cmd, layout, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

void PostPass::record_post(VkCommandBuffer cmd) {
  const FrameState& f = core_.frame;
  const PostProcess& p = f.desc->post;
  begin_color_target(cmd, f.display_view, f.w, f.h, VK_ATTACHMENT_LOAD_OP_DONT_CARE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, post_pipeline(!f.offscreen));
  VkDescriptorSet sets[] = {core_.frame_set(), core_.resolved_set(), slots_->set};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, post_pipeline_layout_, 0, 3, sets, 0, nullptr);
  shader::PostData data{};
  data.tone = glm::vec4(p.exposure, p.white, p.bloom.intensity / float(std::max(1u, p.bloom.levels)), p.grain.intensity);
  data.color = glm::vec4(p.color.near_depth, p.color.far_depth, float(p.color.lut_size), 0.0f);
  data.frame = glm::uvec4(uint32_t(p.frame_index & 0xFFFFFFFFu), 0u, 0u, 0u);
  data.dof = glm::vec4(p.dof.focus_distance, p.dof.focus_range, p.dof.transition, p.dof.max_radius_px);
  data.view = glm::vec4(f.desc->view.zfar, p.lens.halo_intensity, p.lens.halo_radius, 0.0f);
  data.lens = glm::vec4(p.lens.intensity / float(std::max(1u, p.bloom.levels)), float(p.lens.ghosts), p.lens.ghost_spacing,
                        float(f.w) / float(f.h));
  vkCmdPushConstants(cmd, post_pipeline_layout_, kVertexFragment, 0, sizeof data, &data);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
}

}  // namespace halogen::render
