// See core.h.
#include "passes/core.h"

#include <algorithm>
#include <cstring>

#include <glm/gtc/matrix_inverse.hpp>

#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {

OwnedDescriptorSetLayout make_set_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayoutBinding> b) {
  return make_set_layout(ctx, b.begin(), static_cast<uint32_t>(b.size()));
}

OwnedDescriptorSetLayout make_set_layout(const Context& ctx, const VkDescriptorSetLayoutBinding* b, uint32_t count) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = count;
  info.pBindings = b;
  VkDescriptorSetLayout layout;
  HALOGEN_VK(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &layout));
  return OwnedDescriptorSetLayout(ctx.device(), layout);
}

OwnedPipelineLayout make_pipeline_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayout> sets,
                                         uint32_t push_bytes, VkShaderStageFlags push_stages) {
  VkPushConstantRange push{push_stages, 0, push_bytes};
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = static_cast<uint32_t>(sets.size());
  info.pSetLayouts = sets.begin();
  info.pushConstantRangeCount = push_bytes ? 1 : 0;
  info.pPushConstantRanges = &push;
  VkPipelineLayout layout;
  HALOGEN_VK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &layout));
  return OwnedPipelineLayout(ctx.device(), layout);
}

OwnedSampler make_sampler(const Context& ctx, VkFilter filter, VkSamplerAddressMode address, bool mips) {
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = info.minFilter = filter;
  info.mipmapMode = mips ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = info.addressModeV = info.addressModeW = address;
  info.maxLod = mips ? VK_LOD_CLAMP_NONE : 0.0f;
  VkSampler sampler;
  HALOGEN_VK(vkCreateSampler(ctx.device(), &info, nullptr, &sampler));
  return OwnedSampler(ctx.device(), sampler);
}

VkRenderingAttachmentInfo color_attachment(VkImageView view, VkAttachmentLoadOp load, VkClearColorValue clear) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  a.loadOp = load;
  a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  a.clearValue.color = clear;
  return a;
}

void begin_color_target(VkCommandBuffer cmd, VkImageView view, uint32_t w, uint32_t h, VkAttachmentLoadOp load,
                        VkClearColorValue clear) {
  const VkRenderingAttachmentInfo a = color_attachment(view, load, clear);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &a;
  vkCmdBeginRendering(cmd, &ri);
  set_viewport(cmd, w, h);
}

void attachment_barrier(VkCommandBuffer cmd) {
  constexpr VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT |
                                           VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                           VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  memory_barrier(cmd, stages, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                 stages,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

// A depth (or depth-stencil) attachment cleared to `clear_depth` (the far plane: 1, or 0 with
// reversed Z) when `load` is CLEAR.
VkRenderingAttachmentInfo depth_attachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                           VkAttachmentStoreOp store, float clear_depth) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = layout;
  a.loadOp = load;
  a.storeOp = store;
  a.clearValue.depthStencil = {clear_depth, 0};
  return a;
}

void set_viewport(VkCommandBuffer cmd, uint32_t w, uint32_t h, DepthRange range, bool reversed) {
  constexpr float e = encoding::kWeaponDepthEnd;
  float min_depth = 0.0f, max_depth = 1.0f;
  if (range == DepthRange::world) (reversed ? max_depth : min_depth) = reversed ? 1.0f - e : e;
  if (range == DepthRange::weapon) (reversed ? min_depth : max_depth) = reversed ? 1.0f - e : e;
  VkViewport vp{0.0f, 0.0f, float(w), float(h), min_depth, max_depth};
  VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

namespace {
bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

bool is_finite(const LocalLight& l) {
  return is_finite(l.position) && is_finite(l.color) && is_finite(l.direction) && std::isfinite(l.radius) &&
         std::isfinite(l.intensity) && std::isfinite(l.inner_angle) && std::isfinite(l.outer_angle) &&
         std::isfinite(l.min_marked_angular_size) && std::isfinite(l.shadow_fade_start) && std::isfinite(l.shadow_off_size);
}

const char* idle_lights_reason(const FrameState& f, bool active_method) {
  return !active_method ? "not the lighting method" : f.has_geometry ? "no local lights" : "no geometry";
}

Core::Core(const Context& c, const PipelineCache& pc, const RendererDesc& d)
    : ctx(c), cache(pc), desc(d), reference(d.precision == GBufferPrecision::reference), reversed_z(reference),
      accumulation_format(reference ? kReferenceAccumulationFormat : kAccumulationFormat),
      normal_format(reference ? kReferenceNormalFormat : kNormalFormat),
      depth_format(reference ? kReferenceDepthFormat : c.depth_stencil_format()),
      far_depth(reversed_z ? 0.0f : 1.0f), samples(d.samples),
      sample_bits(static_cast<VkSampleCountFlagBits>(d.samples)) {
  // The count must be one every attachment and sampled image takes on this device; more than
  // one also needs per-sample shading (the lighting shaders' _ms variants read gl_SampleID).
  if (samples == 0 || (samples & (samples - 1)) != 0 || !(ctx.info().sample_counts & samples))
    throw Error("renderer: " + std::to_string(samples) + " samples; device '" + ctx.info().name + "' renders " +
                sample_count_list(ctx.info().sample_counts));
  if (samples > 1 && !ctx.info().sample_rate_shading)
    throw Error("renderer: " + std::to_string(samples) + " samples need per-sample shading, which device '" +
                ctx.info().name + "' lacks (sampleRateShading)");
  if (reference) {
    for (VkFormat f : {kReferenceAccumulationFormat, kReferenceNormalFormat, kReferenceDepthFormat}) {
      VkFormatProperties fp;
      vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), f, &fp);
      const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                        (f == kReferenceDepthFormat ? VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT
                                                                    : VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT);
      if ((fp.optimalTilingFeatures & need) != need)
        throw Error(std::string("device '") + ctx.info().name + "' cannot render the reference G-buffer (format " +
                    std::to_string(int(f)) + " unsupported)");
    }
  }
  material_sampler = make_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT, true);
  point_sampler = make_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, false);
  decal_sampler = make_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, true);
  {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_LINEAR;
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    info.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    info.compareEnable = VK_TRUE;
    info.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkSampler sampler;
    HALOGEN_VK(vkCreateSampler(ctx.device(), &info, nullptr, &sampler));
    shadow_sampler = OwnedSampler(ctx.device(), sampler);
  }
  constexpr VkShaderStageFlags vf = kVertexFragment;
  constexpr VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
  constexpr VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  constexpr VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, ssbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                             tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  frame_layout = make_set_layout(ctx, {{HALOGEN_BINDING_VIEW, ubo, 1, vf | cs, nullptr},
                                       {HALOGEN_BINDING_DRAWS, ssbo, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
                                       {HALOGEN_BINDING_LOCAL_LIGHTS, ssbo, 1, fs | cs, nullptr},
                                       {HALOGEN_BINDING_FORWARD_LISTS, ssbo, 1, fs, nullptr}});
  material_layout = make_set_layout(ctx, {{HALOGEN_BINDING_MATERIAL, ubo, 1, fs, nullptr},
                                          {HALOGEN_BINDING_MATERIAL_TEXTURES, tex, 5, fs, nullptr}});
  gbuffer_layout = make_set_layout(ctx, {{HALOGEN_BINDING_GBUFFER_NORMAL, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_GBUFFER_MOTION_SPEC, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_GBUFFER_ALBEDO, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_GBUFFER_DEPTH, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_SHADOW_MAP, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_SHADOW_DATA, ssbo, 1, fs, nullptr},
                                         {HALOGEN_BINDING_CASCADE_MAP, tex, 1, fs, nullptr},
                                         {HALOGEN_BINDING_SUN_SHADOW, ubo, 1, fs, nullptr}});
  // Set numbers are positions in the pipeline layouts: frame first, then the pass's own.
  static_assert(HALOGEN_SET_FRAME == 0 && HALOGEN_SET_MATERIAL == 1 && HALOGEN_SET_LIGHTING == 1 &&
                HALOGEN_SET_OUTPUT == 2 && HALOGEN_SET_DECAL == 1 && HALOGEN_SET_TILED == 1);
  geometry_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, material_layout}, kDrawIndexPushBytes);
  static_assert(sizeof(shader::LocalLightData) <= 128 && sizeof(shader::SunLightData) <= 128 &&
                sizeof(shader::SkyData) <= 128);
  light_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, gbuffer_layout}, sizeof(shader::LocalLightData));

  // One pool for every module's sets, each set once per frame in flight (allocate_set).
  frames_in_flight = d.frames_in_flight;
  const uint32_t n = frames_in_flight;
  // Multisampled: a second lighting set per slot (the resolves') and the resolve passes' sets.
  const uint32_t ms = samples > 1 ? 1 : 0;
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, (4 + ms) * n},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (13 + ms) * n},
                                  {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, (16 + 8 * ms) * n},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 2 * n},
                                  {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 1 * n}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = (8 + 2 * ms) * n;
  pool_info.poolSizeCount = 5;
  pool_info.pPoolSizes = sizes;
  VkDescriptorPool p;
  HALOGEN_VK(vkCreateDescriptorPool(ctx.device(), &pool_info, nullptr, &p));
  pool = OwnedDescriptorPool(ctx.device(), p);
  if (multisampled()) {  // the stencil reset draws (reset_stencil): the low seven bits to 0
    GraphicsPipelineDesc r;
    r.layout = light_pipeline_layout;
    r.vertex_shader = "fullscreen.vert";
    r.samples = sample_bits;
    r.depth_format = r.stencil_format = depth_format;
    r.cull = VK_CULL_MODE_NONE;
    r.stencil_test = true;
    r.stencil_front = r.stencil_back = {VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_REPLACE,
                                        VK_COMPARE_OP_ALWAYS, 0x00, 0x7F, 0};
    reset_stencil_[0] = make_pipeline(r);
    r.color_formats = {accumulation_format};
    r.blend = {VkPipelineColorBlendAttachmentState{}};  // attached, not written
    reset_stencil_[1] = make_pipeline(r);
  }
  for_each_slot([&] {
    PerFrameData& pf = *per_frame;
    pf.frame_set = allocate_set(frame_layout);
    pf.gbuffer_set = allocate_set(gbuffer_layout);
    if (multisampled()) pf.resolved_set = allocate_set(gbuffer_layout);
    pf.view_buffer = Buffer(ctx, sizeof(shader::ViewData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    pf.draw_capacity = 256;
    pf.draw_buffer = Buffer(ctx, pf.draw_capacity * sizeof(shader::DrawData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    write_frame_set(pf.frame_set, pf.draw_buffer);
    ensure_local_light_capacity(64);
  });
}

namespace {
// "local_light.frag", "_ms" -> "local_light_ms.frag".
std::string shader_variant(const std::string& shader, const char* suffix) {
  const std::size_t dot = shader.rfind('.');
  return shader.substr(0, dot) + suffix + shader.substr(dot);
}
}  // namespace

std::string Core::gbuffer_reader(const std::string& shader) const {
  return multisampled() ? shader_variant(shader, "_ms") : shader;
}

RatePipelines Core::make_rate_pipelines(GraphicsPipelineDesc d) const {
  RatePipelines out;
  if (!multisampled()) {
    out.pixel = make_pipeline(d);
    return out;
  }
  const std::string shader = d.fragment_shader;
  GraphicsPipelineDesc any = d;  // `d`'s own test, the edge bit left out of it
  any.stencil_front.compareMask &= ~kEdgeStencil;
  any.stencil_back.compareMask &= ~kEdgeStencil;
  any.fragment_shader = shader_variant(shader, "_ms");
  out.every_sample = make_pipeline(any);
  if (ctx.info().post_depth_coverage) {
    any.fragment_shader = shader_variant(shader, "_mst");
    out.talk = make_pipeline(any);
  }
  if (d.stencil_test) {
    d.stencil_front.compareMask |= kEdgeStencil;
    d.stencil_back.compareMask |= kEdgeStencil;
  } else {
    d.stencil_test = true;
    d.stencil_front = d.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_EQUAL,
                                        kEdgeStencil, 0x00, 0};
  }
  d.fragment_shader = shader_variant(shader, "_msp");
  out.pixel = make_pipeline(d);
  d.fragment_shader = shader_variant(shader, "_ms");
  out.sample = make_pipeline(d);
  return out;
}

void Core::reset_stencil(VkCommandBuffer cmd, bool with_rt0) const {
  set_viewport(cmd, frame.w, frame.h);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, reset_stencil_[with_rt0 ? 1 : 0]);
  vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, 0);
  vkCmdDraw(cmd, 3, 1, 0, 0);
}

OwnedPipeline Core::make_pipeline(GraphicsPipelineDesc d) const {
  if (d.specialization.empty()) d.specialization.push_back(0);
  d.specialization[0] = reference ? 1u : 0u;
  d.reversed_depth = reversed_z && d.depth_format == depth_format && d.depth_format != VK_FORMAT_UNDEFINED;
  return create_graphics_pipeline(ctx, cache.handle(), d);
}

VkDescriptorSet Core::allocate_set(VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VkDescriptorSet set;
  HALOGEN_VK(vkAllocateDescriptorSets(ctx.device(), &alloc, &set));
  return set;
}

void Core::write_buffer_descriptor(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, const Buffer& buffer,
                                   VkDeviceSize range) const {
  VkDescriptorBufferInfo info{buffer.handle(), 0, range};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = type;
  w.pBufferInfo = &info;
  vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
}

void Core::write_image_descriptor(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, VkSampler sampler,
                                  VkImageView view, VkImageLayout layout) const {
  VkDescriptorImageInfo info{sampler, view, layout};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = type;
  w.pImageInfo = &info;
  vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
}

void Core::write_frame_set(VkDescriptorSet set, const Buffer& per_draw) const {
  write_buffer_descriptor(set, HALOGEN_BINDING_VIEW, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, per_frame->view_buffer,
                          sizeof(shader::ViewData));
  write_buffer_descriptor(set, HALOGEN_BINDING_DRAWS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, per_draw, VK_WHOLE_SIZE);
}

void Core::grow_storage_buffer(Buffer& buffer, VkDeviceSize& capacity, VkDeviceSize bytes, bool host_visible,
                               VkDescriptorSet set, uint32_t binding, VkBufferUsageFlags extra_usage) {
  if (bytes <= capacity) return;
  capacity = std::max(bytes, capacity * 2);
  buffer = Buffer(ctx, capacity, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | extra_usage, host_visible);
  write_buffer_descriptor(set, binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffer, VK_WHOLE_SIZE);
}

void Core::ensure_local_light_capacity(std::size_t lights) {
  PerFrameData& pf = *per_frame;
  // Whole windows of kLightWindow lights: the tiled method binds one at a time as a uniform buffer.
  const std::size_t windows = std::max<std::size_t>(1, (lights + kLightWindow - 1) / kLightWindow);
  grow_storage_buffer(pf.local_light_buffer, pf.local_light_capacity, windows * kLightWindowBytes, true, pf.frame_set,
                      HALOGEN_BINDING_LOCAL_LIGHTS, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
}

void Core::create_targets(uint32_t w, uint32_t h) {
  const VkFormat formats[kGBufferTargets] = {accumulation_format, normal_format, kMotionSpecFormat, kAlbedoFormat};
  // Multisampled targets are drawn and sampled only (copies refuse them): the readbacks and the
  // tiled method's storage view are the 1x resolves' (the tiled method at more than one sample
  // is not built: DeferredRenderer throws naming it).
  const VkImageUsageFlags readable = multisampled() ? 0 : VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  for (uint32_t i = 0; i < kGBufferTargets; ++i) {
    ImageDesc d;
    d.width = w;
    d.height = h;
    d.format = formats[i];
    d.samples = sample_bits;
    d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | readable;
    // RT0 is also the tiled method's storage image: the talk's sRGB target through a UNORM
    // view (sRGB formats have no storage support), the reference's RGBA16F as it is;
    // multisampled, where the device stores to multisampled images (tiled_msaa()).
    if (i == 0 && (!multisampled() || tiled_msaa()))
      d.storage_format = reference ? accumulation_format : VK_FORMAT_R8G8B8A8_UNORM;
    gbuffer[i] = Image(ctx, d);
    if (multisampled()) {
      d.samples = VK_SAMPLE_COUNT_1_BIT;
      d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      resolved_[i] = Image(ctx, d);
    }
  }
  ImageDesc dd;
  dd.width = w;
  dd.height = h;
  dd.format = depth_format;
  dd.samples = sample_bits;
  dd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | readable;
  depth = Image(ctx, dd);
  if (multisampled()) {
    dd.samples = VK_SAMPLE_COUNT_1_BIT;
    dd.usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    resolved_depth_ = Image(ctx, dd);
  }
  ImageDesc od;
  od.width = w;
  od.height = h;
  od.format = kOutputFormat;
  od.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  output = Image(ctx, od);
}

void Core::write_target_descriptors() {
  constexpr VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  for (uint32_t i = 1; i < kGBufferTargets; ++i)
    write_image_descriptor(gbuffer_set(), HALOGEN_BINDING_GBUFFER_NORMAL + i - 1, t, point_sampler, gbuffer[i].view(),
                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  write_image_descriptor(gbuffer_set(), HALOGEN_BINDING_GBUFFER_DEPTH, t, point_sampler, depth.depth_view(),
                         kLightingDepthLayout);
  if (!multisampled()) return;
  // The resolves are sampled in the read-only layouts the frame leaves them in (the graph's
  // sampled and depth-sampled uses).
  for (uint32_t i = 1; i < kGBufferTargets; ++i)
    write_image_descriptor(resolved_set(), HALOGEN_BINDING_GBUFFER_NORMAL + i - 1, t, point_sampler,
                           resolved_[i].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  write_image_descriptor(resolved_set(), HALOGEN_BINDING_GBUFFER_DEPTH, t, point_sampler, resolved_depth_.depth_view(),
                         kLightingDepthLayout);
}

void Core::write_frame_data(const FrameDescription& frame, uint32_t w, uint32_t h, const RendererSettings& settings) {
  shader::ViewData vd{};
  vd.view = frame.view.view;
  vd.proj = frame.view.proj;
  vd.inv_proj = glm::inverse(frame.view.proj);
  vd.inv_weapon_proj = glm::inverse(frame.view.weapon_proj);
  vd.viewport = glm::vec4(float(w), float(h), 1.0f / float(w), 1.0f / float(h));
  vd.ambient = glm::vec4(frame.ambient, 0.0f);
  // The PCF kernel: the reference takes the largest, 4x4.
  // y: multisampled, the stride of an edge sample's shadow taps (the sample count: the talk's
  // alternating taps; 1: the whole kernel per sample); 0 at one sample.
  const float tap_stride = samples > 1 ? (settings.msaa_shadow_taps_alternate ? float(samples) : 1.0f) : 0.0f;
  vd.options = glm::vec4(reference ? 4.0f : float(shadow_kernel_width(settings.shadow_filter_taps)), tap_stride, 0.0f, 0.0f);
  PerFrameData& pf = *per_frame;
  std::memcpy(pf.view_buffer.mapped(), &vd, sizeof vd);

  // Per draw: the world's parts, then the weapon's (its own projection, this and last frame),
  // then the transparents'.
  const std::size_t draws = frame.opaque.size() + frame.weapon.size() + frame.transparent.size();
  if (draws > pf.draw_capacity) {
    pf.draw_capacity = std::max<std::size_t>(draws, pf.draw_capacity * 2);
    pf.draw_buffer = Buffer(ctx, pf.draw_capacity * sizeof(shader::DrawData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    write_frame_set(pf.frame_set, pf.draw_buffer);
  }
  auto* out = static_cast<shader::DrawData*>(pf.draw_buffer.mapped());
  auto write_draws = [&](const std::vector<DrawPart>& parts, const glm::mat4& proj, const glm::mat4& prev_view_proj,
                         shader::DrawData* o) {
    const glm::mat4 view_proj = proj * frame.view.view;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      o[i].world_view = frame.view.view * parts[i].world;
      o[i].world_view_proj = view_proj * parts[i].world;
      o[i].prev_world_view_proj = prev_view_proj * parts[i].prev_world;
      o[i].normal_matrix = glm::inverseTranspose(o[i].world_view);
    }
  };
  write_draws(frame.opaque, frame.view.proj, frame.view.prev_view_proj, out);
  write_draws(frame.weapon, frame.view.weapon_proj, frame.view.prev_weapon_view_proj, out + frame.opaque.size());
  shader::DrawData* t = out + frame.opaque.size() + frame.weapon.size();
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  for (const TransparentPart& part : frame.transparent) {
    t->world_view = frame.view.view * part.part.world;
    t->world_view_proj = view_proj * part.part.world;
    t->prev_world_view_proj = frame.view.prev_view_proj * part.part.prev_world;
    t->normal_matrix = glm::inverseTranspose(t->world_view);
    ++t;
  }
}

// The frame's skinned vertices, then their previous positions (this frame's when the frame has
// none), into the slot's host-visible vertex buffer, grown as needed. The slot's previous frame
// has finished (DeferredRenderer waits on its fence first), so the buffer is free.
void Core::write_skinned_vertices(const FrameDescription& frame) {
  const std::size_t n = frame.skinned_vertices.size();
  if (n == 0) return;
  PerFrameData& pf = *per_frame;
  const VkDeviceSize bytes = VkDeviceSize(n) * (sizeof(Vertex) + sizeof(glm::vec3));
  if (bytes > pf.skinned_capacity) {
    pf.skinned_capacity = std::max(bytes, pf.skinned_capacity * 2);
    pf.skinned_buffer = Buffer(ctx, pf.skinned_capacity, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
  }
  pf.skinned_prev_offset = VkDeviceSize(n) * sizeof(Vertex);
  auto* base = static_cast<std::byte*>(pf.skinned_buffer.mapped());
  std::memcpy(base, frame.skinned_vertices.data(), n * sizeof(Vertex));
  auto* prev = reinterpret_cast<glm::vec3*>(base + pf.skinned_prev_offset);
  if (frame.skinned_prev_positions.size() == n) {
    std::memcpy(prev, frame.skinned_prev_positions.data(), n * sizeof(glm::vec3));
  } else {
    for (std::size_t i = 0; i < n; ++i) prev[i] = frame.skinned_vertices[i].position;
  }
}

void Core::bind_scene(VkCommandBuffer cmd, const GpuScene& scene, VkPipelineLayout layout, VkDescriptorSet set) const {
  const VkDeviceSize zero = 0;
  const VkBuffer vb = scene.vertices().handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
  vkCmdBindIndexBuffer(cmd, scene.indices().handle(), 0, VK_INDEX_TYPE_UINT32);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
}

int32_t Core::bind_part_vertices(VkCommandBuffer cmd, const GpuScene& scene, const DrawPart& part,
                                 const GpuPrimitive& prim, bool with_prev, int& bound) const {
  const int source = part.skinned_vertex_offset >= 0 ? 1 : 0;
  if (source != bound) {
    const VkBuffer skinned = per_frame->skinned_buffer.handle();
    const VkBuffer buffers[2] = {source ? skinned : scene.vertices().handle(), skinned};
    const VkDeviceSize offsets[2] = {0, per_frame->skinned_prev_offset};
    vkCmdBindVertexBuffers(cmd, 0, source && with_prev ? 2 : 1, buffers, offsets);
    bound = source;
  }
  return source ? part.skinned_vertex_offset : prim.vertex_offset;
}

void Core::bind_draw(VkCommandBuffer cmd, DrawBindings& bound, VkPipeline pso, VkPipelineLayout layout,
                     const GpuScene& scene, uint32_t material, const glm::mat4& world) const {
  if (pso != bound.pipeline) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pso);
    bound.pipeline = pso;
  }
  const int mirrored = glm::determinant(glm::mat3(world)) < 0.0f ? 1 : 0;
  if (mirrored != bound.mirrored) {
    vkCmdSetFrontFace(cmd, mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    bound.mirrored = mirrored;
  }
  if (material != bound.material) {
    VkDescriptorSet set = scene.material_set(material);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, HALOGEN_SET_MATERIAL, 1, &set, 0, nullptr);
    bound.material = material;
  }
}

void Core::bind_lighting_sets(VkCommandBuffer cmd) const {
  VkDescriptorSet sets[] = {frame_set(), gbuffer_set()};
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pipeline_layout, 0, 2, sets, 0, nullptr);
}

VkRenderingAttachmentInfo Core::depth_read() const {
  return depth_attachment(depth.view(), kLightingDepthLayout, VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
}

void Core::begin_rt0_pass(VkCommandBuffer cmd, const VkRenderingAttachmentInfo* stencil) const {
  const VkRenderingAttachmentInfo rt0 = color_attachment(gbuffer[0].view(), VK_ATTACHMENT_LOAD_OP_LOAD, {});
  const VkRenderingAttachmentInfo depth_att = depth_read();
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {frame.w, frame.h}};
  info.layerCount = 1;
  info.colorAttachmentCount = 1;
  info.pColorAttachments = &rt0;
  info.pDepthAttachment = &depth_att;
  info.pStencilAttachment = stencil;
  vkCmdBeginRendering(cmd, &info);
}

void Core::begin_gbuffer_load(VkCommandBuffer cmd, const VkRenderingAttachmentInfo& depth_stencil) const {
  std::array<VkRenderingAttachmentInfo, kGBufferTargets> targets;
  for (uint32_t i = 0; i < kGBufferTargets; ++i)
    targets[i] = color_attachment(gbuffer[i].view(), VK_ATTACHMENT_LOAD_OP_LOAD, {});
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {frame.w, frame.h}};
  info.layerCount = 1;
  info.colorAttachmentCount = kGBufferTargets;
  info.pColorAttachments = targets.data();
  info.pDepthAttachment = info.pStencilAttachment = &depth_stencil;
  vkCmdBeginRendering(cmd, &info);
}

GraphicsPipelineDesc Core::fullscreen_light_desc(const char* fragment_shader) const {
  GraphicsPipelineDesc d;
  d.layout = light_pipeline_layout;
  d.vertex_shader = "fullscreen.vert";
  d.fragment_shader = fragment_shader;
  d.samples = sample_bits;
  d.color_formats = {accumulation_format};
  d.blend = {additive_blend()};
  d.depth_format = depth_format;
  d.stencil_format = depth_format;
  d.cull = VK_CULL_MODE_NONE;
  d.depth_test = true;  // the triangle lies on the far plane: GREATER passes where geometry is
  d.depth_compare = VK_COMPARE_OP_GREATER;
  return d;
}

void Core::begin_lighting(VkCommandBuffer cmd, bool clear_stencil) const {
  VkRenderingAttachmentInfo stencil = depth_read();
  if (clear_stencil && !multisampled()) stencil.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  stencil.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  begin_rt0_pass(cmd, &stencil);
  if (clear_stencil && multisampled()) reset_stencil(cmd, true);  // the edge bits stay
}

void Core::begin_conditional(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset) const {
  VkConditionalRenderingBeginInfoEXT cr{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
  cr.buffer = buffer;
  cr.offset = offset;
  ctx.cmd_begin_conditional_rendering(cmd, &cr);
}

void Core::copy_queries(VkCommandBuffer cmd, VkQueryPool pool_, uint32_t first, uint32_t count, VkBuffer buffer) const {
  vkCmdCopyQueryPoolResults(cmd, pool_, first, count, buffer, 0, sizeof(uint32_t), VK_QUERY_RESULT_WAIT_BIT);
}

std::vector<std::array<uint64_t, 2>> Core::read_statistics(VkQueryPool pool_, uint32_t first, uint32_t count) const {
  std::vector<std::array<uint64_t, 2>> out(count);
  if (count > 0)
    HALOGEN_VK(vkGetQueryPoolResults(ctx.device(), pool_, first, count, out.size() * sizeof out[0], out.data(),
                                     sizeof out[0], VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return out;
}

OwnedQueryPool Core::make_query_pool(VkQueryType type, uint32_t count, VkQueryPipelineStatisticFlags statistics) const {
  VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  qi.queryType = type;
  qi.queryCount = count;
  qi.pipelineStatistics = statistics;
  VkQueryPool q;
  HALOGEN_VK(vkCreateQueryPool(ctx.device(), &qi, nullptr, &q));
  return OwnedQueryPool(ctx.device(), q);
}

}  // namespace halogen::render
