// See deferred_renderer.h. Read top to bottom: descriptor layouts, pipelines, targets, then
// the frame: record -> submit -> wait -> timestamps.
#include "halogen/render/deferred_renderer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "halogen/render/context.h"
#include "halogen/render/decal_set.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/log.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/pipelines.h"
#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/shared/shader_interface.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

// RT0 and RT1 in the talk's packing; the reference mode's are RGBA16F and RG32F (gbuffer_encoding.h).
constexpr VkFormat kAccumulationFormat = VK_FORMAT_R8G8B8A8_SRGB;  // RT0
constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16_SFLOAT;        // RT1
constexpr VkFormat kReferenceAccumulationFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kReferenceNormalFormat = VK_FORMAT_R32G32_SFLOAT;
constexpr VkFormat kReferenceDepthFormat = VK_FORMAT_D32_SFLOAT_S8_UINT;
constexpr VkFormat kMotionSpecFormat = VK_FORMAT_R8G8B8A8_UNORM;   // RT2
constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;        // RT3
constexpr VkFormat kOutputFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr uint32_t kGBufferTargets = 4;
constexpr VkFormat kShadowFormat = VK_FORMAT_D16_UNORM;  // "Max 1024x1024xD16 shadow map"
constexpr uint32_t kShadowSize = 1024;  // the sun's cascade map; the local map's default
static_assert(3 * kCubeShadowTile <= kShadowSize && 2 * kCubeShadowTile <= kShadowSize);

static_assert(2 * kCascadeSize == kShadowSize);  // the sun's 2x2 cascade tiles fill one map

enum Pass : uint32_t {
  kPassGeometry,
  kPassWeapon,
  kPassForwardLights,  // forward_multi_pass: each object again per light
  kPassDecals,
  kPassLightQuery,
  kPassSunShadow,
  kPassLighting,
  kPassTiledLights,  // tiled: the compute dispatch
  kPassOutput,
  kPassCount
};
constexpr const char* kPassNames[kPassCount] = {"geometry",    "weapon",     "forward_lights", "decals",      "light_query",
                                                "sun_shadow",  "lighting",   "tiled_lights",   "output"};

constexpr uint32_t kTileSize = 16;  // tiled_common.glsl's

// The tiled method's push constants (tiled_common.glsl), for a w x h frame and its lights.
struct TiledPush {
  uint32_t light_count, tiles_x, tiles_y, mask_words;
};
TiledPush tiled_push(uint32_t w, uint32_t h, uint32_t light_count) {
  return {light_count, (w + kTileSize - 1) / kTileSize, (h + kTileSize - 1) / kTileSize, (light_count + 31) / 32};
}

// Stencil after the geometry and weapon passes: kDecalReceiverStencil where a decal may land
// (static world surfaces), 0 elsewhere (kDrawNoDecals parts, the weapon, the sky). The light
// passes clear it and reuse it for light marking.
constexpr uint32_t kDecalReceiverStencil = 1;

// The 2D array textures of a DecalSet: albedo (sRGB) and normal maps, one layer per kind.
constexpr VkFormat kDecalAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kDecalNormalFormat = VK_FORMAT_R8G8B8A8_UNORM;

// Depth is read (tested and sampled) while stencil is written during the light passes.
constexpr VkImageLayout kLightingDepthLayout = VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL;

// Stencil values 1..255 name the light that marked a pixel; wrapping clears the stencil.
// Stencil values in the lighting pass: 1 marks sun-reachable pixels (the sun pre-pass),
// 2..255 name the local light that marked a pixel; wrapping clears the stencil.
constexpr uint32_t kSunStencilRef = 1;
constexpr uint32_t kStencilRefs = 254;
uint32_t stencil_ref(std::size_t light) { return static_cast<uint32_t>(light % kStencilRefs) + 2; }

bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool is_finite(const LocalLight& l) {
  return is_finite(l.position) && is_finite(l.color) && is_finite(l.direction) && std::isfinite(l.radius) &&
         std::isfinite(l.intensity) && std::isfinite(l.inner_angle) && std::isfinite(l.outer_angle) &&
         std::isfinite(l.min_marked_angular_size) && std::isfinite(l.shadow_fade_start) && std::isfinite(l.shadow_off_size);
}

// How a light's volume is drawn, decided per light on the CPU.
enum class VolumeMode { marked, unmarked, inside };

OwnedDescriptorSetLayout make_set_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayoutBinding> b) {
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = static_cast<uint32_t>(b.size());
  info.pBindings = b.begin();
  VkDescriptorSetLayout layout;
  HALOGEN_VK(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &layout));
  return OwnedDescriptorSetLayout(ctx.device(), layout);
}

OwnedPipelineLayout make_pipeline_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayout> sets,
                                         uint32_t push_bytes,
                                         VkShaderStageFlags push_stages = VK_SHADER_STAGE_VERTEX_BIT |
                                                                          VK_SHADER_STAGE_FRAGMENT_BIT) {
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

// Orders attachment writes of one render pass instance before the next instance's loads and
// writes of the same attachments (RT0 and the stencil are carried from pass to pass).
void attachment_barrier(VkCommandBuffer cmd) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                   VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  b.srcAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  b.dstStageMask = b.srcStageMask;
  b.dstAccessMask = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.memoryBarrierCount = 1;
  dep.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

// A depth (or depth-stencil) attachment cleared to the far plane (`far_depth`: 1, or 0 with
// reversed Z) when `load` is CLEAR.
VkRenderingAttachmentInfo depth_attachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                           VkAttachmentStoreOp store, float far_depth = 1.0f) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = layout;
  a.loadOp = load;
  a.storeOp = store;
  a.clearValue.depthStencil = {far_depth, 0};
  return a;
}

// The depth-range split: world geometry and light volumes in [kWeaponDepthEnd, 1], the weapon
// in [0, kWeaponDepthEnd]; full-screen triangles on the far plane use the whole range. With
// reversed Z (the reference mode) the near end is 1: the world in [0, 1 - kWeaponDepthEnd],
// the weapon above it.
enum class DepthRange { full, world, weapon };

void set_viewport(VkCommandBuffer cmd, uint32_t w, uint32_t h, DepthRange range = DepthRange::full, bool reversed = false) {
  constexpr float e = encoding::kWeaponDepthEnd;
  float min_depth = 0.0f, max_depth = 1.0f;
  if (range == DepthRange::world) (reversed ? max_depth : min_depth) = reversed ? 1.0f - e : e;
  if (range == DepthRange::weapon) (reversed ? min_depth : max_depth) = reversed ? 1.0f - e : e;
  VkViewport vp{0.0f, 0.0f, float(w), float(h), min_depth, max_depth};
  VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

}  // namespace

const char* lighting_method_name(LightingMethod method) {
  static constexpr const char* kNames[] = {"stencil_volumes", "full_screen", "tiled", "forward_single_pass",
                                           "forward_multi_pass"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(LightingMethod::count));
  const auto i = static_cast<std::size_t>(method);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

const char* gbuffer_view_name(GBufferView view) {
  static constexpr const char* names[] = {"final",  "albedo", "normals",       "spec_power", "spec_intensity",
                                          "motion", "depth",  "sun_occlusion", "intensity",  "cascades"};
  const auto i = static_cast<uint32_t>(view);
  return i < static_cast<uint32_t>(GBufferView::count) ? names[i] : "unknown";
}

// One local light, prepared on the CPU: how its volume is drawn and its push constants.
struct LightDraw {
  VolumeMode mode = VolumeMode::marked;
  bool cone = false;
  int32_t shadow = -1;  // shadow list index when this light renders a shadow map this frame
  float shadow_strength = 0.0f;
  shader::LocalLightData push{};
};

struct DeferredRenderer::Impl {
  const Context& ctx;
  const PipelineCache& cache;
  RendererDesc desc;

  OwnedSampler material_sampler;
  OwnedSampler point_sampler;
  OwnedSampler decal_sampler;  // trilinear, clamped: a decal's image never wraps at its edges
  OwnedSampler shadow_sampler;
  OwnedDescriptorSetLayout frame_layout;     // set 0: ViewData UBO, DrawData SSBO
  OwnedDescriptorSetLayout material_layout;  // set 1 (geometry): MaterialData + 5 textures
  OwnedDescriptorSetLayout gbuffer_layout;   // set 1 (lighting): RT1, RT2, RT3, depth
  OwnedDescriptorSetLayout output_layout;    // set 1 (output): RT0
  OwnedPipelineLayout geometry_pipeline_layout;
  OwnedPipelineLayout light_pipeline_layout;
  OwnedPipelineLayout output_pipeline_layout;
  OwnedPipeline geometry_pipeline;
  OwnedPipeline geometry_double_sided_pipeline;
  // Skinned DrawParts: the frame's skinned vertices at binding 0, last frame's positions at
  // binding 1 (motion vectors); [0] single-sided, [1] double-sided.
  OwnedPipeline geometry_skinned_pipeline[2];
  Buffer skinned_buffer;  // per frame: skinned Vertex array, then the previous positions
  VkDeviceSize skinned_capacity = 0;
  VkDeviceSize skinned_prev_offset = 0;
  // The sun, [0] without and [1] with its cascades: every pixel with geometry, or marked ones.
  OwnedPipeline sun_pipeline[2];
  OwnedPipeline sun_marked_pipeline[2];
  OwnedPipeline sun_mark_pipeline;  // pre-pass: stencil-mark pixels with sun occlusion > 0
  OwnedPipeline sun_reach_pipeline;  // the same test before the cascades, only counted
  OwnedQueryPool sun_query;           // pixels the pre-pass marked
  // The sun's reach: pixels its G-buffer occlusion lets it light, counted before the cascades,
  // whose draws are predicated on it (sun_predicate) so an interior view renders none.
  OwnedQueryPool sun_reach_query;
  Buffer sun_predicate;
  bool ran_sun_reach = false;
  OwnedPipeline sky_pipeline;         // the background, on pixels at the far plane
  Image cascade_map;                  // the sun's cascades, 2x2 tiles of kCascadeSize
  Buffer sun_shadow_buffer;           // SunShadowData (uniform)
  std::array<uint32_t, kMaxCascades> cascade_first_draw{};  // in shadow_draw_buffer
  OwnedPipeline shadow_pipeline;      // depth only into the shadow map
  Image shadow_map;                   // one D16 map reused by every casting light
  uint32_t shadow_size = kShadowSize;  // its side (RendererSettings::shadow_map_size)
  Buffer shadow_draw_buffer;          // mat4 object -> light clip per shadow draw
  std::size_t shadow_draw_capacity = 0;
  Buffer shadow_data_buffer;          // ShadowData per shadow list
  std::size_t shadow_data_capacity = 0;
  VkDescriptorSet shadow_frame_set = VK_NULL_HANDLE;  // set 0 of the shadow pass
  std::vector<uint32_t> shadow_list_first_draw;       // per list, its first entry in the draw buffer
  // Local lights: [mode] for query and shade; marking is one pipeline.
  OwnedPipeline light_mark_pipeline;              // in the query pass (depth-stencil only)
  OwnedPipeline light_mark_in_lighting_pipeline;  // in the lighting pass (RT0 attached, not written)
  OwnedPipeline light_fullscreen_pipeline;        // LightingMethod::full_screen
  OwnedPipeline light_query_pipeline[3];
  OwnedPipeline light_shade_pipeline[3];
  Buffer volume_vertices;
  Buffer volume_indices;
  uint32_t sphere_index_count = 0;
  uint32_t cone_first_index = 0;
  uint32_t cone_index_count = 0;
  int32_t cone_vertex_offset = 0;
  OwnedQueryPool occlusion;
  uint32_t occlusion_capacity = 0;
  Buffer predicates;  // one uint32 per light: its query result, read by conditional rendering
  OwnedPipeline output_pipeline;           // into kOutputFormat
  OwnedPipeline output_external_pipeline;  // into desc.external_format

  // The tiled and forward lighting methods (RendererSettings::lighting): every light of the
  // frame in one buffer, and their pipelines, made the first time a frame uses the method.
  Buffer local_light_buffer;  // LocalLightData per light (set 0, binding 2)
  VkDeviceSize local_light_capacity = 0;  // bytes
  Buffer forward_list_buffer;  // forward_single_pass: per draw its light list (set 0, binding 3)
  VkDeviceSize forward_list_capacity = 0;  // bytes
  // Per draw (world parts, then the weapon's): [2d] first entry, [2d + 1] count; the lists follow.
  std::vector<uint32_t> forward_lists;
  std::vector<uint32_t> per_light;  // build_forward_lists scratch: each light's pair count, then its first pair
  // forward_multi_pass: per light, its draws: light_first_draw[l] .. light_first_draw[l + 1].
  std::vector<uint32_t> light_first_draw;
  std::vector<uint32_t> light_draw_list;
  OwnedPipelineLayout forward_pipeline_layout;  // the geometry sets + the light's index
  OwnedPipeline forward_single_pipeline[4];     // [2 * skinned + double-sided]
  OwnedPipeline forward_multi_pipeline[4];
  OwnedDescriptorSetLayout tiled_layout;  // set 1 (tiled): RT1, RT2, RT3, depth, RT0 as storage, tile masks
  OwnedPipelineLayout tiled_pipeline_layout;
  OwnedPipeline tiled_cull_pipeline;  // per tile: its lights' bit mask
  OwnedPipeline tiled_pipeline;       // per pixel: shade the tile's lights
  Buffer tile_mask_buffer;
  VkDeviceSize tile_mask_capacity = 0;
  VkDescriptorSet tiled_set = VK_NULL_HANDLE;
  uint32_t lights_unshadowed = 0;  // this frame's, by prepare_lights
  uint32_t lights_non_finite = 0;  // this frame's lights with a non-finite field, not drawn
  bool warned_non_finite = false;

  // Decals: the pass's set 1 (depth, the kinds' albedo and normal arrays, DecalData per decal),
  // the unit cube drawn per decal, and what each kind sets per decal.
  OwnedDescriptorSetLayout decal_layout;
  OwnedPipelineLayout decal_pipeline_layout;
  OwnedPipeline decal_pipeline;
  Buffer cube_vertices;
  Buffer cube_indices;
  Image decal_albedo;  // one layer per kind (a 1x1 placeholder until set_decals)
  Image decal_normal;
  struct DecalKindParams {
    glm::vec4 fade;      // DecalData::fade
    glm::vec4 specular;  // DecalData::specular
  };
  std::vector<DecalKindParams> decal_kinds;
  Buffer decal_buffer;  // DecalData per decal of the frame
  std::size_t decal_capacity = 0;
  VkDescriptorSet decal_set = VK_NULL_HANDLE;

  // Local lights that reach the weapon view-model are shaded a second time over its pixels,
  // their volume drawn with the weapon's projection into its depth range.
  std::vector<int32_t> weapon_light_index;  // per light: index into weapon_light_draws, or -1
  std::vector<LightDraw> weapon_light_draws;
  VkRect2D weapon_scissor{};  // the weapon's pixels lie inside: its lights rasterize nothing else

  std::array<Image, kGBufferTargets> gbuffer;
  Image depth;
  Image output;

  Buffer view_buffer;
  Buffer draw_buffer;
  std::size_t draw_capacity = 0;
  OwnedDescriptorPool pool;
  VkDescriptorSet frame_set = VK_NULL_HANDLE;
  VkDescriptorSet gbuffer_set = VK_NULL_HANDLE;
  VkDescriptorSet output_set = VK_NULL_HANDLE;

  OwnedCommandPool command_pool;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  OwnedFence fence;
  OwnedQueryPool timestamps;
  std::vector<LightDraw> light_draws;  // rebuilt each frame; capacity kept
  bool ran_sun_mark = false;           // this frame recorded the sun pre-pass (and its query)
  const std::function<void(VkCommandBuffer)>* overlay = nullptr;  // render_to()'s, for one frame

  Impl(const Context& c, const PipelineCache& pc, const RendererDesc& d)
      : ctx(c), cache(pc), desc(d), reference(d.precision == GBufferPrecision::reference), reversed_z(reference),
        accumulation_format(reference ? kReferenceAccumulationFormat : kAccumulationFormat),
        normal_format(reference ? kReferenceNormalFormat : kNormalFormat),
        depth_format(reference ? kReferenceDepthFormat : c.depth_stencil_format()),
        far_depth(reversed_z ? 0.0f : 1.0f) {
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
  }

  // The G-buffer precision (RendererDesc::precision): the talk's packing, or the reference
  // mode's formats with reversed Z. Shaders see it as specialization constant 0.
  bool reference;
  bool reversed_z;
  VkFormat accumulation_format, normal_format, depth_format;
  float far_depth;  // what depth is cleared to
  FrameDescription reversed_frame;  // reversed Z: the frame with its projections flipped (capacity kept)

  // Every G-buffer pipeline through here: the precision as specialization constant 0 (others the
  // caller sets stay), and the depth test flipped for reversed Z on the G-buffer's depth (shadow
  // maps keep the standard convention).
  OwnedPipeline make_pipeline(GraphicsPipelineDesc d) const {
    if (d.specialization.empty()) d.specialization.push_back(0);
    d.specialization[0] = reference ? 1u : 0u;
    d.reversed_depth = reversed_z && d.depth_format == depth_format && d.depth_format != VK_FORMAT_UNDEFINED;
    return create_graphics_pipeline(ctx, cache.handle(), d);
  }

  void create_layouts() {
    material_sampler = make_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT, true);
    point_sampler = make_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, false);
    decal_sampler = make_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, true);
    {  // Depth-compare sampler: each tap is a hardware 2x2 bilinear PCF; outside the map is lit.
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
    constexpr VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    constexpr VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
    constexpr VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    frame_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, vf | cs, nullptr},
                                         {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
                                         {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, fs | cs, nullptr},
                                         {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, fs, nullptr}});
    material_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, fs, nullptr},
                                            {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 5, fs, nullptr}});
    gbuffer_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, fs, nullptr},
                                           {6, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                           {7, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, fs, nullptr}});
    output_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr}});
    tiled_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, cs, nullptr},
                                         {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, cs, nullptr},
                                         {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, cs, nullptr},
                                         {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, cs, nullptr},
                                         {4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                                         {5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr}});
    decal_layout = make_set_layout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                         {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                         {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, fs, nullptr},
                                         {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, vf, nullptr}});
    decal_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, decal_layout}, 0);
    geometry_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, material_layout}, 0);
    static_assert(sizeof(shader::LocalLightData) <= 128 && sizeof(shader::SunLightData) <= 128 &&
                  sizeof(shader::SkyData) <= 128);
    light_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, gbuffer_layout}, sizeof(shader::LocalLightData));
    output_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, gbuffer_layout, output_layout}, sizeof(uint32_t));
    forward_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, material_layout}, sizeof(uint32_t));
    tiled_pipeline_layout = make_pipeline_layout(ctx, {frame_layout, tiled_layout}, sizeof(TiledPush), cs);
  }

  // The geometry pass's pipeline description for a kind of part (static or skinned, single-
  // or double-sided).
  GraphicsPipelineDesc geometry_desc(bool skinned, bool double_sided) const {
    GraphicsPipelineDesc g;
    g.layout = geometry_pipeline_layout;
    g.vertex_shader = skinned ? "gbuffer_skinned.vert" : "gbuffer.vert";
    g.fragment_shader = "gbuffer.frag";
    g.vertex_bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    g.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                           {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
                           {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, tangent)},
                           {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
    if (skinned) {  // last frame's skinned positions at binding 1 (motion vectors)
      g.vertex_bindings.push_back({1, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX});
      g.vertex_attributes.push_back({4, 1, VK_FORMAT_R32G32B32_SFLOAT, 0});
    }
    g.color_formats = {accumulation_format, normal_format, kMotionSpecFormat, kAlbedoFormat};
    g.depth_format = depth_format;
    g.stencil_format = depth_format;
    g.depth_test = true;
    g.depth_write = true;
    g.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    // glTF's front faces are counter-clockwise; the projection's Y flip keeps them so on screen
    // (Vulkan decides winding in framebuffer space, whose Y points down).
    g.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    g.dynamic_front_face = true;  // clockwise for mirrored parts (bind_draw)
    g.cull = double_sided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
    // Every surface writes the stencil: kDecalReceiverStencil or 0 (the reference, per draw).
    g.stencil_test = true;
    g.stencil_front = g.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                        VK_COMPARE_OP_ALWAYS, 0xFF, 0xFF, 0};
    return g;
  }

  // The pipelines of the tiled and forward methods, the first time a frame uses one.
  void ensure_method_pipelines(LightingMethod method) {
    if (method == LightingMethod::tiled && !tiled_pipeline) {
      tiled_cull_pipeline =
          create_compute_pipeline(ctx, cache.handle(), tiled_pipeline_layout, "tiled_cull.comp", {reference ? 1u : 0u});
      tiled_pipeline = create_compute_pipeline(ctx, cache.handle(), tiled_pipeline_layout,
                                               reference ? "tiled_lights_reference.comp" : "tiled_lights.comp",
                                               {reference ? 1u : 0u});
    }
    if (method == LightingMethod::forward_single_pass && !forward_single_pipeline[0]) {
      for (int k = 0; k < 4; ++k) {
        GraphicsPipelineDesc g = geometry_desc(k >= 2, k % 2 == 1);
        g.specialization = {0u, 1u};  // [1]: kForwardLights ([0], the precision, make_pipeline sets)
        forward_single_pipeline[k] = make_pipeline(g);
      }
    }
    if (method == LightingMethod::forward_multi_pass && !forward_multi_pipeline[0]) {
      for (int k = 0; k < 4; ++k) {
        GraphicsPipelineDesc g = geometry_desc(k >= 2, k % 2 == 1);
        g.layout = forward_pipeline_layout;
        g.fragment_shader = "forward_light.frag";
        g.color_formats = {accumulation_format};
        g.blend = {additive_blend()};
        g.depth_write = false;
        g.depth_compare = VK_COMPARE_OP_EQUAL;  // the surface the geometry pass kept, no other
        g.stencil_test = false;
        forward_multi_pipeline[k] = make_pipeline(g);
      }
    }
  }

  void create_pipelines() {
    const VkFormat ds = depth_format;
    geometry_pipeline = make_pipeline(geometry_desc(false, false));
    geometry_double_sided_pipeline = make_pipeline(geometry_desc(false, true));
    geometry_skinned_pipeline[0] = make_pipeline(geometry_desc(true, false));
    geometry_skinned_pipeline[1] = make_pipeline(geometry_desc(true, true));

    GraphicsPipelineDesc sun;
    sun.layout = light_pipeline_layout;
    sun.vertex_shader = "fullscreen.vert";
    sun.fragment_shader = "sun.frag";
    sun.color_formats = {accumulation_format};
    sun.blend = {additive_blend()};
    sun.depth_format = ds;
    sun.stencil_format = ds;
    sun.cull = VK_CULL_MODE_NONE;
    sun.depth_test = true;  // the triangle lies on the far plane: GREATER passes where geometry is
    sun.depth_compare = VK_COMPARE_OP_GREATER;
    GraphicsPipelineDesc sun_marked = sun;
    sun_marked.stencil_test = true;
    sun_marked.stencil_front = sun_marked.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP,
                                                          VK_COMPARE_OP_EQUAL, 0xFF, 0x00, 0};
    for (int cascades = 0; cascades < 2; ++cascades) {
      sun.fragment_shader = sun_marked.fragment_shader = cascades ? "sun_cascades.frag" : "sun.frag";
      sun_pipeline[cascades] = make_pipeline(sun);
      sun_marked_pipeline[cascades] = make_pipeline(sun_marked);
    }
    sun.fragment_shader = "sun.frag";
    GraphicsPipelineDesc sun_mark = sun;
    sun_mark.fragment_shader = "sun_mark.frag";
    sun_mark.blend = {VkPipelineColorBlendAttachmentState{}};  // RT0 attached, not written
    sun_mark.stencil_test = true;
    sun_mark.stencil_front = sun_mark.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP,
                                                      VK_COMPARE_OP_ALWAYS, 0xFF, 0xFF, 0};
    sun_mark_pipeline = make_pipeline(sun_mark);
    GraphicsPipelineDesc sun_reach = sun_mark;  // the same test, counted by a query, nothing written
    sun_reach.stencil_test = false;
    sun_reach_pipeline = make_pipeline(sun_reach);
    GraphicsPipelineDesc sky = sun;  // the same triangle on the far plane: EQUAL finds the sky
    sky.fragment_shader = "sky.frag";
    sky.blend = {VkPipelineColorBlendAttachmentState{
        VK_FALSE, {}, {}, {}, {}, {}, {},
        VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT}};
    sky.depth_compare = VK_COMPARE_OP_EQUAL;
    sky_pipeline = make_pipeline(sky);

    // Light volumes (the talk's "Determine lit pixels" and "Shade lit pixels").
    GraphicsPipelineDesc vol;
    vol.layout = light_pipeline_layout;
    vol.vertex_shader = "light_volume.vert";
    vol.vertex_bindings = {{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
    vol.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    vol.depth_format = ds;
    vol.stencil_format = ds;
    vol.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // volume meshes are CCW seen from outside
    vol.depth_clamp = true;
    vol.depth_test = true;
    VkStencilOpState keep_equal{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_EQUAL,
                                0xFF, 0x00, 0};
    VkStencilOpState mark{VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_ALWAYS,
                          0xFF, 0xFF, 0};

    // Mark: back faces, depth test GREATER, write the light's value where the depth test passes.
    // (The talk says GREATER_EQUAL. With depth clamp, back faces beyond the far plane land on
    // exactly 1.0, the cleared sky depth, and GREATER_EQUAL would mark the sky; a surface lying
    // exactly on the back face is at the attenuation's zero, so strict costs nothing.)
    GraphicsPipelineDesc marking = vol;
    marking.cull = VK_CULL_MODE_FRONT_BIT;
    marking.depth_compare = VK_COMPARE_OP_GREATER;
    marking.stencil_test = true;
    marking.stencil_front = marking.stencil_back = mark;
    light_mark_pipeline = make_pipeline(marking);
    // The lighting pass renders into RT0 with the depth-stencil attached; marking there needs a
    // pipeline with the same attachments (RT0 attached, never written).
    marking.color_formats = {accumulation_format};
    marking.blend = {VkPipelineColorBlendAttachmentState{}};
    light_mark_in_lighting_pipeline = make_pipeline(marking);

    GraphicsPipelineDesc d;

    for (int mode = 0; mode < 3; ++mode) {
      d = vol;
      if (mode == int(VolumeMode::inside)) {  // near plane may cut front faces: back faces, GREATER
        d.cull = VK_CULL_MODE_FRONT_BIT;
        d.depth_compare = VK_COMPARE_OP_GREATER;
      } else {
        d.cull = VK_CULL_MODE_BACK_BIT;
        d.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
      }
      if (mode == int(VolumeMode::marked)) {
        d.stencil_test = true;
        d.stencil_front = d.stencil_back = keep_equal;
      }
      light_query_pipeline[mode] = make_pipeline(d);  // no colour, no writes
      d.fragment_shader = "local_light.frag";
      d.color_formats = {accumulation_format};
      d.blend = {additive_blend()};
      light_shade_pipeline[mode] = make_pipeline(d);
    }

    GraphicsPipelineDesc fs_light = sun;  // full-screen triangle on the far plane, depth GREATER
    fs_light.fragment_shader = "local_light.frag";
    light_fullscreen_pipeline = make_pipeline(fs_light);

    GraphicsPipelineDesc shadow;
    shadow.layout = geometry_pipeline_layout;  // set 0 = frame layout (view UBO + per-draw SSBO)
    shadow.vertex_shader = "shadow.vert";
    shadow.vertex_bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    shadow.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)}};
    shadow.depth_format = kShadowFormat;
    shadow.cull = VK_CULL_MODE_NONE;  // both faces: no light leaks through open or thin geometry
    shadow.depth_test = true;
    shadow.depth_write = true;
    shadow.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    shadow.depth_clamp = true;  // casters behind the light's near plane still cast
    shadow.depth_bias = true;
    shadow_pipeline = make_pipeline(shadow);

    // Decals: back faces of the box (the camera may be inside it) in front of or at the
    // surface, on receiving surfaces only; depth read, never written. The blends are the
    // subset-of-G-buffer updates documented in decal.frag.
    GraphicsPipelineDesc dp;
    dp.layout = decal_pipeline_layout;
    dp.vertex_shader = "decal.vert";
    dp.fragment_shader = "decal.frag";
    dp.vertex_bindings = {{0, sizeof(glm::vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
    dp.vertex_attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    dp.color_formats = {accumulation_format, normal_format, kMotionSpecFormat, kAlbedoFormat};
    constexpr VkColorComponentFlags rgb = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT;
    auto lerp_blend = [](VkColorComponentFlags mask) {
      VkPipelineColorBlendAttachmentState b{};
      b.blendEnable = VK_TRUE;
      b.srcColorBlendFactor = b.srcAlphaBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
      b.dstColorBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
      b.colorWriteMask = mask;
      return b;
    };
    VkPipelineColorBlendAttachmentState fix_light = lerp_blend(rgb);  // the intensity channel as the factor
    fix_light.srcColorBlendFactor = VK_BLEND_FACTOR_DST_ALPHA;
    VkPipelineColorBlendAttachmentState spec = lerp_blend(VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT);
    spec.srcAlphaBlendFactor = VK_BLEND_FACTOR_CONSTANT_ALPHA;  // the kind's spec intensity, per draw
    dp.blend = {fix_light, lerp_blend(VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT), spec, lerp_blend(rgb)};
    dp.blend_constants = true;
    dp.depth_format = ds;
    dp.stencil_format = ds;
    dp.front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    dp.cull = VK_CULL_MODE_FRONT_BIT;
    dp.depth_clamp = true;
    dp.depth_test = true;
    dp.depth_compare = VK_COMPARE_OP_GREATER_OR_EQUAL;
    dp.stencil_test = true;
    dp.stencil_front = dp.stencil_back = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP, VK_STENCIL_OP_KEEP,
                                          VK_COMPARE_OP_EQUAL, 0xFF, 0x00, kDecalReceiverStencil};
    decal_pipeline = make_pipeline(dp);

    GraphicsPipelineDesc out;
    out.layout = output_pipeline_layout;
    out.vertex_shader = "fullscreen.vert";
    out.fragment_shader = "output.frag";
    out.color_formats = {kOutputFormat};
    out.cull = VK_CULL_MODE_NONE;
    output_pipeline = make_pipeline(out);
    if (desc.external_format != VK_FORMAT_UNDEFINED) {
      out.color_formats = {desc.external_format};
      output_external_pipeline = make_pipeline(out);
    }
  }

  void create_targets(uint32_t w, uint32_t h) {
    const VkFormat formats[kGBufferTargets] = {accumulation_format, normal_format, kMotionSpecFormat, kAlbedoFormat};
    for (uint32_t i = 0; i < kGBufferTargets; ++i) {
      ImageDesc d;
      d.width = w;
      d.height = h;
      d.format = formats[i];
      d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      // RT0 is also the tiled method's storage image: the talk's sRGB target through a UNORM
      // view (sRGB formats have no storage support), the reference's RGBA16F as it is.
      if (i == 0) d.storage_format = reference ? accumulation_format : VK_FORMAT_R8G8B8A8_UNORM;
      gbuffer[i] = Image(ctx, d);
    }
    ImageDesc dd;
    dd.width = w;
    dd.height = h;
    dd.format = depth_format;
    dd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    depth = Image(ctx, dd);
    ImageDesc od;
    od.width = w;
    od.height = h;
    od.format = kOutputFormat;
    od.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    output = Image(ctx, od);
  }

  void create_frame_resources() {
    view_buffer = Buffer(ctx, sizeof(shader::ViewData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 3},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 9},
                                    {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 14},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 6;
    pool_info.poolSizeCount = 4;
    pool_info.pPoolSizes = sizes;
    VkDescriptorPool p;
    HALOGEN_VK(vkCreateDescriptorPool(ctx.device(), &pool_info, nullptr, &p));
    pool = OwnedDescriptorPool(ctx.device(), p);
    VkDescriptorSetLayout layouts[] = {frame_layout, gbuffer_layout, output_layout, frame_layout, decal_layout, tiled_layout};
    VkDescriptorSet sets[6];
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 6;
    alloc.pSetLayouts = layouts;
    HALOGEN_VK(vkAllocateDescriptorSets(ctx.device(), &alloc, sets));
    frame_set = sets[0];
    gbuffer_set = sets[1];
    output_set = sets[2];
    shadow_frame_set = sets[3];
    decal_set = sets[4];
    tiled_set = sets[5];
    ensure_draw_capacity(256);
    ensure_local_light_capacity(64);
    ensure_forward_list_capacity(1024);
    ensure_tile_mask_capacity(4096);
    create_decal_resources();
    cascade_map = make_shadow_map(kShadowSize, VK_IMAGE_USAGE_TRANSFER_SRC_BIT);  // read_cascade_map()
    shadow_map = make_shadow_map(shadow_size, 0);
    sun_shadow_buffer = Buffer(ctx, sizeof(shader::SunShadowData), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    write_buffer_descriptor(gbuffer_set, 7, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sun_shadow_buffer,
                            sizeof(shader::SunShadowData));
    ensure_shadow_capacity(64, 4);
    create_light_volumes();
    ensure_light_capacity(64);
    VkQueryPoolCreateInfo sq{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    sq.queryType = VK_QUERY_TYPE_OCCLUSION;
    sq.queryCount = 1;
    VkQueryPool q;
    HALOGEN_VK(vkCreateQueryPool(ctx.device(), &sq, nullptr, &q));
    sun_query = OwnedQueryPool(ctx.device(), q);
    HALOGEN_VK(vkCreateQueryPool(ctx.device(), &sq, nullptr, &q));
    sun_reach_query = OwnedQueryPool(ctx.device(), q);
    if (ctx.info().conditional_rendering)
      sun_predicate = Buffer(ctx, sizeof(uint32_t),
                             VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT, false);

    VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cp.queueFamilyIndex = ctx.queue_family();
    VkCommandPool cpool;
    HALOGEN_VK(vkCreateCommandPool(ctx.device(), &cp, nullptr, &cpool));
    command_pool = OwnedCommandPool(ctx.device(), cpool);
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ca.commandPool = command_pool;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    HALOGEN_VK(vkAllocateCommandBuffers(ctx.device(), &ca, &cmd));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f;
    HALOGEN_VK(vkCreateFence(ctx.device(), &fi, nullptr, &f));
    fence = OwnedFence(ctx.device(), f);
    if (ctx.info().timestamps) {
      VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
      qi.queryCount = 2 * kPassCount;
      VkQueryPool q;
      HALOGEN_VK(vkCreateQueryPool(ctx.device(), &qi, nullptr, &q));
      timestamps = OwnedQueryPool(ctx.device(), q);
    }
  }

  // A size x size D16 shadow map, left in its idle layout, shader-read (so the lighting set is
  // valid in frames without shadows).
  Image make_shadow_map(uint32_t size, VkImageUsageFlags extra_usage) const {
    ImageDesc sd;
    sd.width = sd.height = size;
    sd.format = kShadowFormat;
    sd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | extra_usage;
    Image map(ctx, sd);
    ctx.submit_and_wait([&](VkCommandBuffer c) {
      image_barrier(c, map.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    });
    return map;
  }

  // The local shadow map at the size the settings ask for (the previous frame has finished).
  void ensure_shadow_map_size(const RendererSettings& settings) {
    uint32_t size = shadow_map_size_of(settings.shadow_map_size);
    if (reference) size = std::max(size, kReferenceShadowMapSize);
    if (size == shadow_size) return;
    shadow_map = make_shadow_map(size, 0);
    shadow_size = size;
    write_target_descriptors();
  }

  // The decal box mesh, per-decal buffer and 1x1 placeholder kinds (replaced by set_decals).
  void create_decal_resources() {
    std::vector<glm::vec3> corners;
    for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
    // Per face (axis, side): its four corners around the face, wound counter-clockwise seen
    // from outside (the light volumes' convention).
    std::vector<uint16_t> indices;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const int u = 1 << ((axis + 1) % 3), v = 1 << ((axis + 2) % 3), base = side ? 1 << axis : 0;
        uint16_t quad[4] = {uint16_t(base), uint16_t(base | u), uint16_t(base | u | v), uint16_t(base | v)};
        glm::vec3 normal(0.0f);
        normal[axis] = side ? 1.0f : -1.0f;
        if (glm::dot(glm::cross(corners[quad[1]] - corners[quad[0]], corners[quad[2]] - corners[quad[0]]), normal) < 0.0f)
          std::swap(quad[1], quad[3]);
        for (int k : {0, 1, 2, 0, 2, 3}) indices.push_back(quad[k]);
      }
    cube_vertices = upload_buffer(ctx, std::as_bytes(std::span(corners)), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    cube_indices = upload_buffer(ctx, std::as_bytes(std::span(indices)), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    ensure_decal_capacity(64);
    DecalSet placeholder;
    placeholder.size = 1;
    placeholder.kinds.resize(1);
    placeholder.kinds[0].albedo = {1, 1, 4, PixelType::u8, std::vector<std::byte>(4, std::byte{0})};
    upload_decals(placeholder);
    decal_kinds.clear();  // no kind may be drawn until a real set arrives
  }

  void ensure_decal_capacity(std::size_t decals) {
    if (decals <= decal_capacity) return;
    decal_capacity = std::max(decals, decal_capacity * 2);
    decal_buffer = Buffer(ctx, decal_capacity * sizeof(shader::DecalData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    write_buffer_descriptor(decal_set, 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, decal_buffer, VK_WHOLE_SIZE);
  }

  // The kinds of `set` as layers of the two array textures (mip-mapped), and their parameters.
  void upload_decals(const DecalSet& set) {
    const auto layers = static_cast<uint32_t>(set.kinds.size());
    const std::size_t layer_bytes = std::size_t(set.size) * set.size * 4;
    std::vector<std::byte> albedo(layer_bytes * layers), normal(layer_bytes * layers);
    std::vector<DecalKindParams> params;
    for (uint32_t k = 0; k < layers; ++k) {
      const DecalKind& kind = set.kinds[k];
      auto fits = [&](const HostImage& image) {
        return image.width == set.size && image.height == set.size && image.channels == 4 &&
               image.type == PixelType::u8 && image.pixels.size() == layer_bytes;
      };
      if (!fits(kind.albedo) || (!kind.normal.empty() && !fits(kind.normal)))
        throw Error("decal set: kind '" + kind.name + "' needs RGBA8 images of " + std::to_string(set.size) + "x" +
                    std::to_string(set.size));
      std::memcpy(albedo.data() + k * layer_bytes, kind.albedo.pixels.data(), layer_bytes);
      if (!kind.normal.empty()) {
        std::memcpy(normal.data() + k * layer_bytes, kind.normal.pixels.data(), layer_bytes);
      } else {  // flat: the decal keeps the surface's normal anyway (strength 0)
        for (std::size_t i = 0; i < layer_bytes; i += 4) {
          normal[k * layer_bytes + i + 0] = normal[k * layer_bytes + i + 1] = std::byte{128};
          normal[k * layer_bytes + i + 2] = normal[k * layer_bytes + i + 3] = std::byte{255};
        }
      }
      DecalKindParams p;
      p.fade = glm::vec4(std::cos(glm::radians(kind.fade_start_degrees)), std::cos(glm::radians(kind.fade_end_degrees)),
                         kind.normal.empty() ? 0.0f : kind.normal_strength, 0.0f);
      p.specular = glm::vec4(encoding::encode_spec_power(kind.spec_power), kind.spec_intensity,
                             kind.writes_specular ? 1.0f : 0.0f, 0.0f);
      params.push_back(p);
    }
    vkDeviceWaitIdle(ctx.device());  // the old textures may still be named by a recorded frame
    for (auto [image, format, texels] : {std::tuple{&decal_albedo, kDecalAlbedoFormat, &albedo},
                                         std::tuple{&decal_normal, kDecalNormalFormat, &normal}}) {
      ImageDesc d;
      d.width = d.height = set.size;
      d.layers = layers;
      d.array_view = true;
      d.mip_levels = mip_count(set.size, set.size);
      d.format = format;
      d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      *image = Image(ctx, d);
      upload_image(ctx, *image, *texels);
    }
    VkDescriptorImageInfo infos[2] = {{decal_sampler, decal_albedo.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                      {decal_sampler, decal_normal.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
    VkWriteDescriptorSet w[2]{};
    for (uint32_t i = 0; i < 2; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = decal_set;
      w[i].dstBinding = 1 + i;
      w[i].descriptorCount = 1;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      w[i].pImageInfo = &infos[i];
    }
    vkUpdateDescriptorSets(ctx.device(), 2, w, 0, nullptr);
    decal_kinds = std::move(params);
  }

  void create_light_volumes() {
    const VolumeMesh sphere = unit_sphere_volume(2);
    const VolumeMesh cone = unit_cone_volume(16);
    std::vector<glm::vec3> verts = sphere.vertices;
    verts.insert(verts.end(), cone.vertices.begin(), cone.vertices.end());
    std::vector<uint16_t> idx = sphere.indices;
    idx.insert(idx.end(), cone.indices.begin(), cone.indices.end());
    sphere_index_count = static_cast<uint32_t>(sphere.indices.size());
    cone_first_index = sphere_index_count;
    cone_index_count = static_cast<uint32_t>(cone.indices.size());
    cone_vertex_offset = static_cast<int32_t>(sphere.vertices.size());
    volume_vertices = upload_buffer(ctx, std::as_bytes(std::span(verts)), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    volume_indices = upload_buffer(ctx, std::as_bytes(std::span(idx)), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  }

  void ensure_light_capacity(uint32_t lights) {
    if (lights <= occlusion_capacity) return;
    occlusion_capacity = std::max(lights, occlusion_capacity * 2);
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_OCCLUSION;
    qi.queryCount = occlusion_capacity;
    VkQueryPool q;
    HALOGEN_VK(vkCreateQueryPool(ctx.device(), &qi, nullptr, &q));
    occlusion = OwnedQueryPool(ctx.device(), q);
    VkBufferUsageFlags usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    if (ctx.info().conditional_rendering) usage |= VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT;
    predicates = Buffer(ctx, sizeof(uint32_t) * occlusion_capacity, usage, false);
  }

  void ensure_shadow_capacity(std::size_t draws, std::size_t lists) {
    if (draws > shadow_draw_capacity) {
      shadow_draw_capacity = std::max(draws, shadow_draw_capacity * 2);
      shadow_draw_buffer = Buffer(ctx, shadow_draw_capacity * sizeof(glm::mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
      write_frame_set(shadow_frame_set, shadow_draw_buffer);
    }
    if (lists > shadow_data_capacity) {
      shadow_data_capacity = std::max(lists, shadow_data_capacity * 2);
      shadow_data_buffer = Buffer(ctx, shadow_data_capacity * sizeof(shader::ShadowData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
      write_buffer_descriptor(gbuffer_set, 5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, shadow_data_buffer, VK_WHOLE_SIZE);
    }
  }

  // Grows the storage buffer bound at (set, binding) to at least `bytes` (doubling, so a growing
  // frame reallocates rarely) and points the descriptor at the new one.
  void grow_storage_buffer(Buffer& buffer, VkDeviceSize& capacity, VkDeviceSize bytes, bool host_visible,
                           VkDescriptorSet set, uint32_t binding) {
    if (bytes <= capacity) return;
    capacity = std::max(bytes, capacity * 2);
    buffer = Buffer(ctx, capacity, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, host_visible);
    write_buffer_descriptor(set, binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffer, VK_WHOLE_SIZE);
  }
  void ensure_local_light_capacity(std::size_t lights) {
    grow_storage_buffer(local_light_buffer, local_light_capacity, lights * sizeof(shader::LocalLightData), true,
                        frame_set, 2);
  }
  void ensure_forward_list_capacity(std::size_t entries) {
    grow_storage_buffer(forward_list_buffer, forward_list_capacity, entries * sizeof(uint32_t), true, frame_set, 3);
  }
  void ensure_tile_mask_capacity(VkDeviceSize bytes) {
    grow_storage_buffer(tile_mask_buffer, tile_mask_capacity, bytes, false, tiled_set, 5);
  }

  void ensure_draw_capacity(std::size_t draws) {
    if (draws <= draw_capacity) return;
    draw_capacity = std::max<std::size_t>(draws, draw_capacity * 2);
    draw_buffer = Buffer(ctx, draw_capacity * sizeof(shader::DrawData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    write_frame_set(frame_set, draw_buffer);
  }

  void write_buffer_descriptor(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, const Buffer& buffer,
                               VkDeviceSize range) {
    VkDescriptorBufferInfo info{buffer.handle(), 0, range};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    w.pBufferInfo = &info;
    vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
  }

  // A set of the frame layout: binding 0 the view, binding 1 the per-draw array `per_draw`.
  void write_frame_set(VkDescriptorSet set, const Buffer& per_draw) {
    write_buffer_descriptor(set, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, view_buffer, sizeof(shader::ViewData));
    write_buffer_descriptor(set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, per_draw, VK_WHOLE_SIZE);
  }

  void write_target_descriptors() {
    VkDescriptorImageInfo g[4] = {
        {point_sampler, gbuffer[1].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {point_sampler, gbuffer[2].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {point_sampler, gbuffer[3].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {point_sampler, depth.depth_view(), kLightingDepthLayout}};
    VkDescriptorImageInfo o{point_sampler, gbuffer[0].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo sm{shadow_sampler, shadow_map.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo cm{shadow_sampler, cascade_map.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    // gbuffer_set bindings 0..4 and 6, then output_set binding 0, then decal_set binding 0.
    const VkDescriptorImageInfo* infos[8] = {&g[0], &g[1], &g[2], &g[3], &sm, &cm, &o, &g[3]};
    const uint32_t bindings[8] = {0, 1, 2, 3, 4, 6, 0, 0};
    VkWriteDescriptorSet w[8]{};
    for (uint32_t i = 0; i < 8; ++i) {
      w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      w[i].dstSet = i < 6 ? gbuffer_set : i == 6 ? output_set : decal_set;
      w[i].dstBinding = bindings[i];
      w[i].descriptorCount = 1;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      w[i].pImageInfo = infos[i];
    }
    vkUpdateDescriptorSets(ctx.device(), 8, w, 0, nullptr);
    // The tiled method's set: the same G-buffer textures, RT0 as a storage image.
    VkDescriptorImageInfo rt0{VK_NULL_HANDLE, gbuffer[0].storage_view(), VK_IMAGE_LAYOUT_GENERAL};
    for (uint32_t i = 0; i < 5; ++i) {
      w[i] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[i].dstSet = tiled_set;
      w[i].dstBinding = i;
      w[i].descriptorCount = 1;
      w[i].descriptorType = i < 4 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      w[i].pImageInfo = i < 4 ? &g[i] : &rt0;
    }
    vkUpdateDescriptorSets(ctx.device(), 5, w, 0, nullptr);
  }

  void write_frame_data(const FrameDescription& frame, uint32_t w, uint32_t h, const RendererSettings& settings) {
    shader::ViewData vd{};
    vd.view = frame.view.view;
    vd.proj = frame.view.proj;
    vd.inv_proj = glm::inverse(frame.view.proj);
    vd.inv_weapon_proj = glm::inverse(frame.view.weapon_proj);
    vd.viewport = glm::vec4(float(w), float(h), 1.0f / float(w), 1.0f / float(h));
    vd.ambient = glm::vec4(frame.ambient, 0.0f);
    // The PCF kernel: the reference takes the largest, 4x4.
    vd.options = glm::vec4(reference ? 4.0f : float(shadow_kernel_width(settings.shadow_filter_taps)), 0.0f, 0.0f, 0.0f);
    std::memcpy(view_buffer.mapped(), &vd, sizeof vd);

    // Per draw: the world's parts, then the weapon's (its own projection, this and last frame).
    ensure_draw_capacity(frame.opaque.size() + frame.weapon.size());
    auto* draws = static_cast<shader::DrawData*>(draw_buffer.mapped());
    auto write_draws = [&](const std::vector<DrawPart>& parts, const glm::mat4& proj, const glm::mat4& prev_view_proj,
                           shader::DrawData* out) {
      const glm::mat4 view_proj = proj * frame.view.view;
      for (std::size_t i = 0; i < parts.size(); ++i) {
        out[i].world_view = frame.view.view * parts[i].world;
        out[i].world_view_proj = view_proj * parts[i].world;
        out[i].prev_world_view_proj = prev_view_proj * parts[i].prev_world;
        out[i].normal_matrix = glm::inverseTranspose(out[i].world_view);
      }
    };
    write_draws(frame.opaque, frame.view.proj, frame.view.prev_view_proj, draws);
    write_draws(frame.weapon, frame.view.weapon_proj, frame.view.prev_weapon_view_proj, draws + frame.opaque.size());

    ensure_decal_capacity(frame.decals.size());
    auto* decals = static_cast<shader::DecalData*>(decal_buffer.mapped());
    const glm::mat4 view_proj = frame.view.proj * frame.view.view;
    for (std::size_t i = 0; i < frame.decals.size(); ++i) {
      const Decal& decal = frame.decals[i];
      const DecalKindParams& kind = decal_kinds[decal.material];  // validated
      const glm::mat4 box_view = frame.view.view * decal.box;
      shader::DecalData& d = decals[i];
      d.box_to_clip = view_proj * decal.box;
      d.view_to_box = glm::inverse(box_view);
      d.axis_x = glm::vec4(glm::normalize(glm::vec3(box_view[0])), float(decal.material));
      d.axis_z = glm::vec4(glm::normalize(glm::vec3(box_view[2])), std::clamp(decal.opacity, 0.0f, 1.0f));
      d.fade = kind.fade;
      d.specular = kind.specular;
    }
  }

  // The frame's skinned vertices, then their previous positions (this frame's when the frame
  // has none), into the host-visible per-frame vertex buffer, grown as needed. The previous
  // frame's commands have finished (run() waits on its fence), so the buffer is free.
  void write_skinned_vertices(const FrameDescription& frame) {
    const std::size_t n = frame.skinned_vertices.size();
    if (n == 0) return;
    const VkDeviceSize bytes = VkDeviceSize(n) * (sizeof(Vertex) + sizeof(glm::vec3));
    if (bytes > skinned_capacity) {
      skinned_capacity = std::max(bytes, skinned_capacity * 2);
      skinned_buffer = Buffer(ctx, skinned_capacity, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
    }
    skinned_prev_offset = VkDeviceSize(n) * sizeof(Vertex);
    auto* base = static_cast<std::byte*>(skinned_buffer.mapped());
    std::memcpy(base, frame.skinned_vertices.data(), n * sizeof(Vertex));
    auto* prev = reinterpret_cast<glm::vec3*>(base + skinned_prev_offset);
    if (frame.skinned_prev_positions.size() == n) {
      std::memcpy(prev, frame.skinned_prev_positions.data(), n * sizeof(glm::vec3));
    } else {
      for (std::size_t i = 0; i < n; ++i) prev[i] = frame.skinned_vertices[i].position;
    }
  }

  // Binds the vertex stream `part` reads (the scene's, or the frame's skinned vertices, with
  // their previous positions at binding 1 when `with_prev`) unless it is bound already
  // (`bound`: -1 nothing, 0 scene, 1 skinned); returns the vertex offset of its draw.
  int32_t bind_part_vertices(const GpuScene& scene, const DrawPart& part, const GpuPrimitive& prim, bool with_prev,
                             int& bound) {
    const int source = part.skinned_vertex_offset >= 0 ? 1 : 0;
    if (source != bound) {
      const VkBuffer skinned = skinned_buffer.handle();
      const VkBuffer buffers[2] = {source ? skinned : scene.vertices().handle(), skinned};
      const VkDeviceSize offsets[2] = {0, skinned_prev_offset};
      vkCmdBindVertexBuffers(cmd, 0, source && with_prev ? 2 : 1, buffers, offsets);
      bound = source;
    }
    return source ? part.skinned_vertex_offset : prim.vertex_offset;
  }

  // The weapon's bounding sphere in world space (radius < 0: no weapon this frame), and the
  // screen rectangle its pixels lie in (weapon_scissor; the whole target if it reaches behind
  // the eye).
  glm::vec4 weapon_sphere(const FrameDescription& frame, const GpuScene& scene, uint32_t w, uint32_t h) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    glm::vec2 screen_lo(1.0f), screen_hi(-1.0f);
    bool behind = false;
    const glm::mat4 weapon_view_proj = frame.view.weapon_proj * frame.view.view;
    for (const DrawPart& part : frame.weapon) {
      const Bounds& b = scene.primitives()[part.primitive].bounds;  // validated
      for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
        const glm::vec4 p = part.world * glm::vec4(corner, 1.0f);
        lo = glm::min(lo, glm::vec3(p));
        hi = glm::max(hi, glm::vec3(p));
        const glm::vec4 clip = weapon_view_proj * p;
        behind = behind || clip.w <= 1e-6f;
        if (clip.w > 1e-6f) {
          screen_lo = glm::min(screen_lo, glm::vec2(clip) / clip.w);
          screen_hi = glm::max(screen_hi, glm::vec2(clip) / clip.w);
        }
      }
    }
    weapon_scissor = {{0, 0}, {w, h}};
    if (frame.weapon.empty()) return glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
    if (!behind) {
      const auto x0 = std::clamp(int32_t(std::floor((screen_lo.x * 0.5f + 0.5f) * float(w))) - 1, 0, int32_t(w));
      const auto y0 = std::clamp(int32_t(std::floor((screen_lo.y * 0.5f + 0.5f) * float(h))) - 1, 0, int32_t(h));
      const auto x1 = std::clamp(int32_t(std::ceil((screen_hi.x * 0.5f + 0.5f) * float(w))) + 1, x0, int32_t(w));
      const auto y1 = std::clamp(int32_t(std::ceil((screen_hi.y * 0.5f + 0.5f) * float(h))) + 1, y0, int32_t(h));
      weapon_scissor = {{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
    }
    return glm::vec4(0.5f * (lo + hi), 0.5f * glm::length(hi - lo));
  }

  void prepare_lights(const FrameDescription& frame, const GpuScene& scene, LightingMethod method, uint32_t w, uint32_t h) {
    const bool volumes = method == LightingMethod::stencil_volumes;
    // Only the light passes (volumes or full screen) render local shadow maps.
    const bool shadow_maps = volumes || method == LightingMethod::full_screen;
    lights_unshadowed = 0;
    light_draws.clear();
    weapon_light_index.assign(frame.lights.size(), -1);
    weapon_light_draws.clear();
    const glm::mat4 view_proj = frame.view.proj * frame.view.view;
    const glm::mat4 weapon_view_proj = frame.view.weapon_proj * frame.view.view;
    const glm::mat4 camera_world = glm::inverse(frame.view.view);
    const glm::vec3 eye = glm::vec3(camera_world[3]);
    // The near plane from the standard projection (the reversed one's depth terms differ).
    const float near_margin = near_plane_corner_distance(reversed_z ? reversed_z_projection(frame.view.proj) : frame.view.proj);
    const glm::vec4 weapon = volumes ? weapon_sphere(frame, scene, w, h) : glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
    lights_non_finite = 0;
    for (std::size_t index = 0; index < frame.lights.size(); ++index) {
      // A light with a NaN or infinite field (a bad source upstream) is drawn as nothing: a
      // dark speck behind the eye, so the frame's light indices stay as they are.
      LocalLight light = frame.lights[index];
      if (!is_finite(light)) {
        if (lights_non_finite++ == 0 && !warned_non_finite) {
          HALOGEN_LOG_WARN("frame description: light %zu has a non-finite position, radius, colour, intensity or "
                           "angle; such lights are not drawn (warned once)",
                           index);
          warned_non_finite = true;
        }
        light = LocalLight{};
        light.position = eye + 10.0f * glm::vec3(camera_world[2]);  // behind the camera
        light.radius = 1e-3f;
        light.intensity = 0.0f;
      }
      const LightVolume v = light_volume(light, eye, near_margin);
      LightDraw ld;
      // The reference skips nothing: every light is stencil-marked (unless the camera is inside).
      const bool marked = v.marked || reference;
      ld.mode = v.camera_inside ? VolumeMode::inside : marked ? VolumeMode::marked : VolumeMode::unmarked;
      ld.cone = v.cone;
      ld.push.volume_to_clip = view_proj * v.world;
      ld.push.position_radius = glm::vec4(glm::vec3(frame.view.view * glm::vec4(light.position, 1.0f)),
                                          std::max(light.radius, 1e-4f));
      ld.push.color = glm::vec4(light.color * light.intensity, 0.0f);
      const bool spot = light.type == LocalLightType::spot;
      const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
      const float outer = std::clamp(light.outer_angle, 0.0f, 3.14159f);
      ld.push.direction_cos_outer = glm::vec4(glm::normalize(glm::mat3(frame.view.view) * dir), std::cos(outer));
      // Shadows: lights with a shadow list that holds a caster, at a size where the shadow has
      // not faded out. A list without casters would render an empty map that shadows nothing:
      // the light is shaded unshadowed instead, the same image without the pass.
      // The reference shadows every casting light at full strength, whatever its size on screen.
      ld.shadow_strength = shadow_strength(light, reference ? std::numeric_limits<float>::infinity() : v.angular_size);
      if (ld.shadow_strength > 0.0f && light.shadow_list >= 0 &&
          light.shadow_list < static_cast<int32_t>(frame.shadow_lists.size()) &&
          !frame.shadow_lists[light.shadow_list].parts.empty()) {
        if (shadow_maps)
          ld.shadow = light.shadow_list;
        else
          lights_unshadowed += 1;
      }
      // Volumes shade the world's depth range; full-screen passes shade every pixel.
      ld.push.params = glm::vec4(std::cos(std::clamp(light.inner_angle, 0.0f, outer)), spot ? 1.0f : 0.0f,
                                 ld.shadow >= 0 ? float(ld.shadow) : -1.0f, volumes ? 0.0f : 2.0f);
      // A light that reaches the weapon shades it again: the volume in the weapon's projection
      // and depth range, by its back faces with depth GREATER (the camera may be inside it).
      // Every world pixel lies beyond the weapon range, so it fails the test and costs no
      // shading (front faces with LESS_EQUAL would pass on all of them); no stencil marking.
      if (weapon.w >= 0.0f && glm::length(light.position - glm::vec3(weapon)) < light.radius + weapon.w) {
        LightDraw wd = ld;
        wd.mode = VolumeMode::inside;
        wd.push.volume_to_clip = weapon_view_proj * v.world;
        wd.push.params.w = 1.0f;
        weapon_light_index[light_draws.size()] = static_cast<int32_t>(weapon_light_draws.size());
        weapon_light_draws.push_back(wd);
      }
      light_draws.push_back(ld);
    }
  }

  void write_shadow_data(const FrameDescription& frame, const RendererSettings& settings) {
    std::size_t draws = 0;
    shadow_list_first_draw.clear();
    for (const ShadowList& list : frame.shadow_lists) {
      shadow_list_first_draw.push_back(static_cast<uint32_t>(draws));
      draws += list.parts.size() * std::clamp<uint32_t>(list.faces, 1, 6);
    }
    const SunShadow& sun = frame.sun_shadow;
    for (uint32_t c = 0; c < sun.count; ++c) {
      cascade_first_draw[c] = static_cast<uint32_t>(draws);
      draws += sun.parts[c].size();
    }
    ensure_shadow_capacity(std::max<std::size_t>(draws, 1), std::max<std::size_t>(frame.shadow_lists.size(), 1));
    // Per list: face-major entries (face f, part p at first + f * parts + p).
    auto* mvp = static_cast<glm::mat4*>(shadow_draw_buffer.mapped());
    auto* data = static_cast<shader::ShadowData*>(shadow_data_buffer.mapped());
    const glm::mat4 inv_view = glm::inverse(frame.view.view);
    for (std::size_t l = 0; l < frame.shadow_lists.size(); ++l) {
      const ShadowList& list = frame.shadow_lists[l];
      const uint32_t faces = std::clamp<uint32_t>(list.faces, 1, 6);
      for (uint32_t f = 0; f < faces; ++f) {
        for (std::size_t p = 0; p < list.parts.size(); ++p)
          mvp[shadow_list_first_draw[l] + f * list.parts.size() + p] = list.view_proj[f] * list.parts[p].world;
        data[l].view_to_light_clip[f] = list.view_proj[f] * inv_view;
      }
      data[l].params = glm::vec4(0.0f, 1.0f / float(shadow_size), 0.0f, float(faces));
    }
    // Per light: fade strength and the normal offset (a texel's footprint grows with distance:
    // 2 tan(fov / 2) / size per unit distance).
    for (std::size_t i = 0; i < light_draws.size(); ++i) {
      const LightDraw& ld = light_draws[i];
      if (ld.shadow < 0) continue;
      const bool cube = frame.shadow_lists[ld.shadow].faces == 6;
      const float fov = cube ? point_shadow_fov() : spot_shadow_fov(frame.lights[i]);
      const float texels = cube ? float(shadow_size / 3) : float(shadow_size);
      data[ld.shadow].params.x = ld.shadow_strength;
      data[ld.shadow].params.z = settings.shadow_normal_offset_texels * 2.0f * std::tan(0.5f * fov) / texels;
    }
    // The sun's cascades: object -> cascade clip per draw, and the lighting pass's block.
    shader::SunShadowData sd{};
    for (uint32_t c = 0; c < sun.count; ++c) {
      for (std::size_t p = 0; p < sun.parts[c].size(); ++p)
        mvp[cascade_first_draw[c] + p] = sun.view_proj[c] * sun.parts[c][p].world;
      sd.view_to_cascade_clip[c] = sun.view_proj[c] * inv_view;
      sd.split_far[c] = sun.split_far[c];
      sd.normal_offset[c] = settings.shadow_normal_offset_texels * sun.texel_world[c];
    }
    if (has_casters(sun)) {  // the shadow fades out over the last tenth of the last cascade
      const float end = sun.split_far[sun.count - 1];
      sd.params = glm::vec4(float(sun.count), 0.9f * end, 1.0f / std::max(0.1f * end, 1e-4f), 1.0f / float(kCascadeSize));
    }
    std::memcpy(sun_shadow_buffer.mapped(), &sd, sizeof sd);
  }

  // A depth-only pass into `map` (one of the two 1024x1024 D16 maps), cleared, with the shadow
  // pipeline, its bias and the scene's buffers bound; end_shadow_pass() makes it a texture again.
  void begin_shadow_pass(const Image& map, const GpuScene& scene, const RendererSettings& settings) {
    image_barrier(cmd, map.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    VkRenderingAttachmentInfo depth_att = depth_attachment(map.view(), VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                                           VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE);
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, {map.desc().width, map.desc().height}};
    info.layerCount = 1;
    info.pDepthAttachment = &depth_att;
    vkCmdBeginRendering(cmd, &info);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline);
    vkCmdSetDepthBias(cmd, settings.shadow_bias_constant, 0.0f, settings.shadow_bias_slope);
    bind_scene(scene, geometry_pipeline_layout, shadow_frame_set);
  }

  void end_shadow_pass(const Image& map) {
    vkCmdEndRendering(cmd);
    image_barrier(cmd, map.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  }

  // Cascades with nothing to draw would shadow nothing: without a caster in any of them the sun
  // is shaded by its G-buffer occlusion alone and no cascade pass is recorded.
  static bool has_casters(const SunShadow& sun) {
    for (uint32_t c = 0; c < sun.count && c < kMaxCascades; ++c)
      if (!sun.parts[c].empty()) return true;
    return false;
  }

  // The sun's cascades, one kCascadeSize tile each, into cascade_map (its own pass, before the
  // lighting pass reads it).
  void record_cascades(const FrameDescription& frame, const GpuScene& scene, const RendererSettings& settings,
                       FrameStats& stats, bool conditional) {
    const SunShadow& sun = frame.sun_shadow;
    begin_shadow_pass(cascade_map, scene, settings);
    if (conditional) begin_conditional(sun_predicate.handle(), 0);  // the map is still cleared: all lit
    int bound = 0;
    for (uint32_t c = 0; c < sun.count; ++c) {
      VkViewport vp{float((c % 2) * kCascadeSize), float((c / 2) * kCascadeSize), float(kCascadeSize),
                    float(kCascadeSize), 0.0f, 1.0f};
      VkRect2D scissor{{int32_t((c % 2) * kCascadeSize), int32_t((c / 2) * kCascadeSize)}, {kCascadeSize, kCascadeSize}};
      vkCmdSetViewport(cmd, 0, 1, &vp);
      vkCmdSetScissor(cmd, 0, 1, &scissor);
      for (uint32_t p = 0; p < sun.parts[c].size(); ++p) {
        const GpuPrimitive& prim = scene.primitives()[sun.parts[c][p].primitive];
        const int32_t base = bind_part_vertices(scene, sun.parts[c][p], prim, false, bound);
        vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, cascade_first_draw[c] + p);
      }
      stats.cascade_draws += static_cast<uint32_t>(sun.parts[c].size());
    }
    stats.cascades = sun.count;
    if (conditional) ctx.cmd_end_conditional_rendering(cmd);
    end_shadow_pass(cascade_map);
  }

  // Following draws run only if light `light`'s occlusion query found pixels.
  void begin_predicate(uint32_t light) { begin_conditional(predicates.handle(), sizeof(uint32_t) * light); }
  void begin_conditional(VkBuffer buffer, VkDeviceSize offset) {
    VkConditionalRenderingBeginInfoEXT cr{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
    cr.buffer = buffer;
    cr.offset = offset;
    ctx.cmd_begin_conditional_rendering(cmd, &cr);
  }

  // Copies queries [first, first + count) of `pool` into `buffer`, one uint32 each, for
  // conditional rendering, and orders the copy before the predicates are read.
  void query_to_predicate(VkQueryPool pool, uint32_t first, uint32_t count, const Buffer& buffer) {
    vkCmdCopyQueryPoolResults(cmd, pool, first, count, buffer.handle(), 0, sizeof(uint32_t), VK_QUERY_RESULT_WAIT_BIT);
    VkBufferMemoryBarrier2 pb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    pb.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    pb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    pb.dstStageMask = VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT;
    pb.dstAccessMask = VK_ACCESS_2_CONDITIONAL_RENDERING_READ_BIT_EXT;
    pb.srcQueueFamilyIndex = pb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    pb.buffer = buffer.handle();
    pb.size = VK_WHOLE_SIZE;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.bufferMemoryBarrierCount = 1;
    dep.pBufferMemoryBarriers = &pb;
    vkCmdPipelineBarrier2(cmd, &dep);
  }

  // Renders shadow list `list` into the shadow map, under the light's predicate when
  // conditional rendering is on (a light that lit nothing costs no shadow draws).
  void record_shadow_map(const FrameDescription& frame, const GpuScene& scene, int32_t list, uint32_t light,
                         bool conditional, const RendererSettings& settings, FrameStats& stats) {
    begin_shadow_pass(shadow_map, scene, settings);
    if (conditional) begin_predicate(light);  // after the binds, which it would not skip anyway
    int bound = 0;
    const ShadowList& sl = frame.shadow_lists[list];
    const uint32_t faces = std::clamp<uint32_t>(sl.faces, 1, 6);
    for (uint32_t f = 0; f < faces; ++f) {
      // A spot fills the map; cube face f owns tile (f % 3, f / 3) of the 3x2 grid.
      const uint32_t size = faces == 1 ? shadow_size : shadow_size / 3;
      VkViewport vp{float((f % 3) * size), float((f / 3) * size), float(size), float(size), 0.0f, 1.0f};
      VkRect2D scissor{{int32_t((f % 3) * size), int32_t((f / 3) * size)}, {size, size}};
      vkCmdSetViewport(cmd, 0, 1, &vp);
      vkCmdSetScissor(cmd, 0, 1, &scissor);
      for (uint32_t p = 0; p < sl.parts.size(); ++p) {
        const GpuPrimitive& prim = scene.primitives()[sl.parts[p].primitive];  // validated in run()
        const int32_t base = bind_part_vertices(scene, sl.parts[p], prim, false, bound);
        vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base,
                         shadow_list_first_draw[list] + f * static_cast<uint32_t>(sl.parts.size()) + p);
      }
    }
    stats.shadow_draws += static_cast<uint32_t>(sl.parts.size()) * faces;
    if (conditional) ctx.cmd_end_conditional_rendering(cmd);
    end_shadow_pass(shadow_map);
  }

  // The scene's vertex (binding 0) and index buffers, and `frame` as set 0 of `layout`: what
  // every pass drawing DrawParts starts with.
  void bind_scene(const GpuScene& scene, VkPipelineLayout layout, VkDescriptorSet frame) {
    const VkDeviceSize zero = 0;
    const VkBuffer vb = scene.vertices().handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(cmd, scene.indices().handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &frame, 0, nullptr);
  }

  // What a loop of DrawPart draws has bound, so that it rebinds only what changes.
  struct DrawBindings {
    VkPipeline pipeline = VK_NULL_HANDLE;
    uint32_t material = UINT32_MAX;
    int vertices = 0;  // bind_part_vertices' `bound`
    int mirrored = -1;  // the front face set: 0 counter-clockwise, 1 clockwise, -1 not yet
  };
  // Binds `pso`, the material's set (set 1 of `layout`) and the part's winding unless they are
  // bound already. A mirrored world transform (negative determinant) turns the mesh's
  // counter-clockwise front faces clockwise on screen (glTF: "the determinant of the node's
  // global transform defines the winding order").
  void bind_draw(DrawBindings& bound, VkPipeline pso, VkPipelineLayout layout, const GpuScene& scene, uint32_t material,
                 const glm::mat4& world) {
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
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &set, 0, nullptr);
      bound.material = material;
    }
  }

  void timestamp(uint32_t query) {
    if (timestamps) vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps, query);
  }

  // Records the whole frame into `cmd`; returns which passes were recorded.
  std::array<bool, kPassCount> record(const FrameDescription& frame, const GpuScene& scene, uint32_t w, uint32_t h,
                                      VkImage target, VkImageView target_view, VkImageLayout target_final,
                                      VkPipeline output_pso, const RendererSettings& settings, FrameStats& stats) {
    std::array<bool, kPassCount> ran{};
    if (timestamps) vkCmdResetQueryPool(cmd, timestamps, 0, 2 * kPassCount);
    if (!frame.lights.empty()) vkCmdResetQueryPool(cmd, occlusion, 0, static_cast<uint32_t>(frame.lights.size()));
    vkCmdResetQueryPool(cmd, sun_query, 0, 1);
    vkCmdResetQueryPool(cmd, sun_reach_query, 0, 1);
    ran_sun_mark = false;
    ran_sun_reach = false;
    const VkImageAspectFlags ds_aspect = depth.aspect();
    const bool has_geometry = !frame.opaque.empty();
    const uint32_t light_count = has_geometry ? static_cast<uint32_t>(frame.lights.size()) : 0;
    const LightingMethod method = settings.lighting;
    const bool forward_single = method == LightingMethod::forward_single_pass && light_count > 0;

    // --- geometry pass ---
    for (const Image& rt : gbuffer)
      image_barrier(cmd, rt.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    image_barrier(cmd, depth.handle(), ds_aspect, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);

    timestamp(2 * kPassGeometry);
    const glm::vec4 bg = reference ? encoding::encode_accumulation_reference(frame.background, glm::vec3(0.0f))
                                   : encoding::encode_accumulation(frame.background, glm::vec3(0.0f));  // no surface: no irradiance
    VkRenderingAttachmentInfo colors[kGBufferTargets] = {
        color_attachment(gbuffer[0].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{bg.x, bg.y, bg.z, bg.w}}),
        color_attachment(gbuffer[1].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}}),
        color_attachment(gbuffer[2].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.5f, 0.5f, 0.0f, 0.0f}}),
        color_attachment(gbuffer[3].view(), VK_ATTACHMENT_LOAD_OP_CLEAR, {{0.0f, 0.0f, 0.0f, 0.0f}})};
    VkRenderingAttachmentInfo ds = depth_attachment(depth.view(), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                                                    VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE, far_depth);
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {w, h}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = kGBufferTargets;
    ri.pColorAttachments = colors;
    ri.pDepthAttachment = &ds;
    ri.pStencilAttachment = &ds;
    vkCmdBeginRendering(cmd, &ri);
    // Draws `parts` (their DrawData from `first_draw` on) with the geometry pipelines; each
    // writes the stencil: kDecalReceiverStencil unless `receivers` is false or it opts out.
    auto draw_parts = [&](const std::vector<DrawPart>& parts, uint32_t first_draw, bool receivers) {
      bind_scene(scene, geometry_pipeline_layout, frame_set);
      DrawBindings bound;
      uint32_t bound_stencil = UINT32_MAX;
      for (uint32_t i = 0; i < parts.size(); ++i) {
        const DrawPart& part = parts[i];
        const GpuPrimitive& prim = scene.primitives()[part.primitive];  // validated
        const bool double_sided = (part.flags & kDrawDoubleSided) != 0;
        const bool skinned = part.skinned_vertex_offset >= 0;
        VkPipeline pso = forward_single ? forward_single_pipeline[2 * skinned + double_sided].get()
                         : skinned      ? geometry_skinned_pipeline[double_sided ? 1 : 0].get()
                         : double_sided ? geometry_double_sided_pipeline.get()
                                        : geometry_pipeline.get();
        bind_draw(bound, pso, geometry_pipeline_layout, scene, part.material, part.world);
        const uint32_t stencil = receivers && !(part.flags & kDrawNoDecals) ? kDecalReceiverStencil : 0;
        if (stencil != bound_stencil) {
          vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, stencil);
          bound_stencil = stencil;
        }
        const int32_t base = bind_part_vertices(scene, part, prim, true, bound.vertices);
        vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, first_draw + i);
        stats.draws += 1;
        stats.skinned_draws += part.skinned_vertex_offset >= 0 ? 1 : 0;
        stats.triangles += prim.index_count / 3;
      }
    };
    set_viewport(cmd, w, h, DepthRange::world, reversed_z);
    if (!frame.opaque.empty()) draw_parts(frame.opaque, 0, true);
    vkCmdEndRendering(cmd);
    timestamp(2 * kPassGeometry + 1);
    ran[kPassGeometry] = true;

    // --- weapon pass: its own projection, into the first kWeaponDepthEnd of the depth range,
    // so it is in front of every world surface and never clips into walls ---
    VkRenderingAttachmentInfo gbuffer_load[kGBufferTargets];
    for (uint32_t i = 0; i < kGBufferTargets; ++i)
      gbuffer_load[i] = color_attachment(gbuffer[i].view(), VK_ATTACHMENT_LOAD_OP_LOAD, {});
    if (!frame.weapon.empty()) {
      attachment_barrier(cmd);
      timestamp(2 * kPassWeapon);
      VkRenderingAttachmentInfo ds_load = ds;
      ds_load.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
      VkRenderingInfo wi = ri;
      wi.pColorAttachments = gbuffer_load;
      wi.pDepthAttachment = wi.pStencilAttachment = &ds_load;
      vkCmdBeginRendering(cmd, &wi);
      set_viewport(cmd, w, h, DepthRange::weapon, reversed_z);
      draw_parts(frame.weapon, static_cast<uint32_t>(frame.opaque.size()), false);
      stats.weapon_draws = static_cast<uint32_t>(frame.weapon.size());
      vkCmdEndRendering(cmd);
      timestamp(2 * kPassWeapon + 1);
      ran[kPassWeapon] = true;
    }

    // Depth becomes read-only (tested and sampled) while the stencil stays writable for light
    // marking; the colour targets stay attachments for the decals.
    attachment_barrier(cmd);
    image_barrier(cmd, depth.handle(), ds_aspect, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, kLightingDepthLayout,
                  VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT |
                      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo depth_read =
        depth_attachment(depth.view(), kLightingDepthLayout, VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
    // The forward lights, the sun's reach and the lighting pass: RT0 (loaded) the only colour
    // target, depth read, `stencil` as each needs it.
    const VkRenderingAttachmentInfo rt0_load = color_attachment(gbuffer[0].view(), VK_ATTACHMENT_LOAD_OP_LOAD, {});
    auto rt0_pass = [&](const VkRenderingAttachmentInfo* stencil) {
      VkRenderingInfo info = ri;
      info.colorAttachmentCount = 1;
      info.pColorAttachments = &rt0_load;
      info.pDepthAttachment = &depth_read;
      info.pStencilAttachment = stencil;
      return info;
    };

    // --- forward multi-pass: each object again per light that reaches it, into RT0 ---
    if (method == LightingMethod::forward_multi_pass && light_count > 0 && !light_draw_list.empty()) {
      timestamp(2 * kPassForwardLights);
      const VkRenderingInfo fi = rt0_pass(&depth_read);
      vkCmdBeginRendering(cmd, &fi);
      bind_scene(scene, forward_pipeline_layout, frame_set);
      const auto world_draws = static_cast<uint32_t>(frame.opaque.size());
      DrawBindings bound;
      int bound_range = -1;  // 0 world, 1 weapon
      for (uint32_t l = 0; l < light_count; ++l) {
        if (light_first_draw[l] == light_first_draw[l + 1]) continue;  // it reaches no object
        vkCmdPushConstants(cmd, forward_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof l, &l);
        for (uint32_t k = light_first_draw[l]; k < light_first_draw[l + 1]; ++k) {
          const uint32_t d = light_draw_list[k];
          const DrawPart& part = d < world_draws ? frame.opaque[d] : frame.weapon[d - world_draws];
          const GpuPrimitive& prim = scene.primitives()[part.primitive];
          const int range = d < world_draws ? 0 : 1;
          if (range != bound_range) {
            set_viewport(cmd, w, h, range ? DepthRange::weapon : DepthRange::world, reversed_z);
            bound_range = range;
          }
          const bool skinned = part.skinned_vertex_offset >= 0;
          bind_draw(bound, forward_multi_pipeline[2 * skinned + ((part.flags & kDrawDoubleSided) != 0)],
                    forward_pipeline_layout, scene, part.material, part.world);
          const int32_t base = bind_part_vertices(scene, part, prim, true, bound.vertices);
          vkCmdDrawIndexed(cmd, prim.index_count, 1, prim.first_index, base, d);
        }
      }
      vkCmdEndRendering(cmd);
      attachment_barrier(cmd);  // RT0's blends before the decals and the lighting pass load it
      timestamp(2 * kPassForwardLights + 1);
      ran[kPassForwardLights] = true;
    }

    // --- decal pass: box volumes blending a subset of the G-buffer (decal.frag) ---
    if (!frame.decals.empty() && !frame.opaque.empty()) {
      timestamp(2 * kPassDecals);
      VkRenderingInfo di = ri;
      di.pColorAttachments = gbuffer_load;
      di.pDepthAttachment = di.pStencilAttachment = &depth_read;
      vkCmdBeginRendering(cmd, &di);
      set_viewport(cmd, w, h, DepthRange::world, reversed_z);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, decal_pipeline);
      VkDescriptorSet sets[] = {frame_set, decal_set};
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, decal_pipeline_layout, 0, 2, sets, 0, nullptr);
      const VkDeviceSize zero = 0;
      const VkBuffer cube = cube_vertices.handle();
      vkCmdBindVertexBuffers(cmd, 0, 1, &cube, &zero);
      vkCmdBindIndexBuffer(cmd, cube_indices.handle(), 0, VK_INDEX_TYPE_UINT16);
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, kDecalReceiverStencil);
      // Oldest first (newer ones land on top), as instanced runs: instances keep their order.
      // A run ends only where a decal that writes specular needs another blend constant (its
      // spec intensity); kinds that keep the surface's specular fit any run.
      const auto count = static_cast<uint32_t>(frame.decals.size());
      uint32_t first = 0;
      float run_spec = -1.0f;  // the run's blend constant; -1: none needed yet
      auto flush = [&](uint32_t end) {
        if (end == first) return;
        const float constants[4] = {0.0f, 0.0f, 0.0f, std::max(run_spec, 0.0f)};
        vkCmdSetBlendConstants(cmd, constants);
        vkCmdDrawIndexed(cmd, 36, end - first, 0, 0, first);
        stats.decal_draws += 1;
        first = end;
      };
      for (uint32_t i = 0; i < count; ++i) {
        const DecalKindParams& kind = decal_kinds[frame.decals[i].material];
        if (kind.specular.z < 0.5f) continue;
        if (run_spec >= 0.0f && kind.specular.y != run_spec) flush(i);
        run_spec = kind.specular.y;
      }
      flush(count);
      stats.decals = count;
      vkCmdEndRendering(cmd);
      attachment_barrier(cmd);  // RT0 (the decals fix it, lighting loads it)
      timestamp(2 * kPassDecals + 1);
      ran[kPassDecals] = true;
    }

    // --- light passes ---
    // RT1..RT3 become textures (of the light passes, or of the tiled method's compute shader).
    for (uint32_t i = 1; i < kGBufferTargets; ++i)
      image_barrier(cmd, gbuffer[i].handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);

    const bool volumes = method == LightingMethod::stencil_volumes;
    const bool full_screen = method == LightingMethod::full_screen;
    // The local lights the light passes shade (the other methods shade them elsewhere).
    const uint32_t pass_lights = volumes || full_screen ? light_count : 0;
    const bool conditional =
        volumes && settings.conditional_rendering && ctx.info().conditional_rendering && ctx.cmd_begin_conditional_rendering;

    VkRenderingAttachmentInfo stencil_clear = depth_read;
    stencil_clear.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    stencil_clear.storeOp = VK_ATTACHMENT_STORE_OP_STORE;  // a shadow map may interrupt the pass

    VkBuffer volume_vb = volume_vertices.handle();
    const VkDeviceSize zero_offset = 0;
    auto bind_volumes = [&] {
      vkCmdBindVertexBuffers(cmd, 0, 1, &volume_vb, &zero_offset);
      vkCmdBindIndexBuffer(cmd, volume_indices.handle(), 0, VK_INDEX_TYPE_UINT16);
      VkDescriptorSet sets[] = {frame_set, gbuffer_set};
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pipeline_layout, 0, 2, sets, 0, nullptr);
    };
    auto draw_volume = [&](const LightDraw& ld) {
      vkCmdPushConstants(cmd, light_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof ld.push, &ld.push);
      if (ld.cone)
        vkCmdDrawIndexed(cmd, cone_index_count, 1, cone_first_index, cone_vertex_offset, 0);
      else
        vkCmdDrawIndexed(cmd, sphere_index_count, 1, 0, 0, 0);
    };
    auto clear_stencil_on_wrap = [&](uint32_t light) {
      if (light == 0 || light % kStencilRefs != 0) return;
      VkClearAttachment clear{VK_IMAGE_ASPECT_STENCIL_BIT, 0, {}};
      clear.clearValue.depthStencil = {1.0f, 0};
      VkClearRect rect{{{0, 0}, {w, h}}, 0, 1};
      vkCmdClearAttachments(cmd, 1, &clear, 1, &rect);
    };

    // Pass 1, "determine lit pixels": per light, mark the stencil with its back faces, then
    // count the pixels inside the volume with an occlusion query over its front faces.
    if (pass_lights > 0 && volumes) {
      timestamp(2 * kPassLightQuery);
      VkRenderingInfo qi = ri;
      qi.colorAttachmentCount = 0;
      qi.pColorAttachments = nullptr;
      qi.pDepthAttachment = &depth_read;
      qi.pStencilAttachment = &stencil_clear;
      vkCmdBeginRendering(cmd, &qi);
      set_viewport(cmd, w, h, DepthRange::world, reversed_z);
      bind_volumes();
      const VkQueryControlFlags precise = ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0;
      for (uint32_t i = 0; i < pass_lights; ++i) {
        const LightDraw& ld = light_draws[i];
        clear_stencil_on_wrap(i);
        if (ld.mode == VolumeMode::marked) {
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_mark_pipeline);
          vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, stencil_ref(i));
          draw_volume(ld);
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_query_pipeline[int(ld.mode)]);
        vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, stencil_ref(i));
        vkCmdBeginQuery(cmd, occlusion, i, precise);
        draw_volume(ld);
        vkCmdEndQuery(cmd, occlusion, i);
      }
      vkCmdEndRendering(cmd);
      attachment_barrier(cmd);  // the query pass's stencil writes before the lighting pass clears it
      // The query results become the predicates of conditional rendering.
      query_to_predicate(occlusion, 0, pass_lights, predicates);
      timestamp(2 * kPassLightQuery + 1);
      ran[kPassLightQuery] = true;
    }

    // The sun's cascades (their own culling jobs made the lists), before the lighting reads them.
    const bool sun_shadowed = has_geometry && has_casters(frame.sun_shadow);
    // First the sun's reach (the talk's "conditional rendering skips shadow maps" for the sun):
    // the pre-pass's test over the whole screen, nothing written, counted; the cascades' draws
    // run only if it found a pixel the sun can light.
    const bool sun_conditional = sun_shadowed && settings.sun_stencil && settings.conditional_rendering &&
                                 ctx.info().conditional_rendering && ctx.cmd_begin_conditional_rendering;
    if (sun_shadowed) {
      timestamp(2 * kPassSunShadow);
      if (sun_conditional) {
        const VkRenderingInfo reach = rt0_pass(&depth_read);
        vkCmdBeginRendering(cmd, &reach);
        set_viewport(cmd, w, h);
        VkDescriptorSet sets[] = {frame_set, gbuffer_set};
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pipeline_layout, 0, 2, sets, 0, nullptr);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sun_reach_pipeline);
        vkCmdBeginQuery(cmd, sun_reach_query, 0, 0);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndQuery(cmd, sun_reach_query, 0);
        vkCmdEndRendering(cmd);
        query_to_predicate(sun_reach_query, 0, 1, sun_predicate);
        ran_sun_reach = true;
      }
      record_cascades(frame, scene, settings, stats, sun_conditional);
      timestamp(2 * kPassSunShadow + 1);
      ran[kPassSunShadow] = true;
    }

    // Pass 2, "shade lit pixels": the sun and the sky, then per light under conditional
    // rendering (lights whose query found nothing are skipped by the GPU): re-mark, shade
    // marked pixels only.
    const bool suns = has_geometry && !frame.suns.empty();
    if (suns || pass_lights > 0 || frame.sky.enabled) {
      timestamp(2 * kPassLighting);
      const VkRenderingInfo li = rt0_pass(&stencil_clear);
      vkCmdBeginRendering(cmd, &li);
      // After a shadow map the lighting pass resumes with everything loaded (stencil marks
      // included: the light values must stay unique until the next wrap).
      VkRenderingAttachmentInfo stencil_keep = depth_read;
      stencil_keep.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      VkRenderingInfo resume_lighting = li;
      resume_lighting.pStencilAttachment = &stencil_keep;
      set_viewport(cmd, w, h);
      VkDescriptorSet light_sets[] = {frame_set, gbuffer_set};
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_pipeline_layout, 0, 2, light_sets, 0, nullptr);
      if (frame.sky.enabled) {  // "The skybox is drawn here"
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sky_pipeline);
        const shader::SkyData push = sky_data(frame);
        vkCmdPushConstants(cmd, light_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof push, &push);
        vkCmdDraw(cmd, 3, 1, 0, 0);
      }
      if (suns) {
        vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, kSunStencilRef);
        if (settings.sun_stencil) {  // "Stencil mark potentially lit pixels, use only sun occlusion"
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sun_mark_pipeline);
          vkCmdBeginQuery(cmd, sun_query, 0, ctx.info().precise_occlusion ? VK_QUERY_CONTROL_PRECISE_BIT : 0);
          vkCmdDraw(cmd, 3, 1, 0, 0);
          vkCmdEndQuery(cmd, sun_query, 0);
          ran_sun_mark = true;
        }
        for (std::size_t s = 0; s < frame.suns.size(); ++s) {
          const DirectionalLight& sun = frame.suns[s];
          const int cascades = sun_shadowed && frame.sun_shadow.sun == s ? 1 : 0;
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS,
                            settings.sun_stencil ? sun_marked_pipeline[cascades].get() : sun_pipeline[cascades].get());
          shader::SunLightData push{};
          const glm::vec3 to_light = -glm::normalize(glm::mat3(frame.view.view) * sun.direction);
          push.direction = glm::vec4(to_light, 0.0f);
          push.color = glm::vec4(sun.color * sun.intensity, 0.0f);
          vkCmdPushConstants(cmd, light_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                             sizeof push, &push);
          vkCmdDraw(cmd, 3, 1, 0, 0);
        }
      }
      if (pass_lights > 0) bind_volumes();
      if (volumes) set_viewport(cmd, w, h, DepthRange::world, reversed_z);
      if (full_screen && pass_lights > 0) {  // the baseline: one full-screen pass per light
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_fullscreen_pipeline);
        for (uint32_t i = 0; i < pass_lights; ++i) {
          if (light_draws[i].shadow >= 0) {  // its shadow map first, as with volumes (no query to skip it)
            vkCmdEndRendering(cmd);
            record_shadow_map(frame, scene, light_draws[i].shadow, i, false, settings, stats);
            attachment_barrier(cmd);
            vkCmdBeginRendering(cmd, &resume_lighting);
            set_viewport(cmd, w, h);
            bind_volumes();
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_fullscreen_pipeline);
            stats.shadow_maps += 1;
          }
          vkCmdPushConstants(cmd, light_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                             sizeof light_draws[i].push, &light_draws[i].push);
          vkCmdDraw(cmd, 3, 1, 0, 0);
        }
      }
      for (uint32_t i = 0; volumes && i < pass_lights; ++i) {
        const LightDraw& ld = light_draws[i];
        if (ld.shadow >= 0) {  // "If light contributes to screen: render shadow map", then shade
          vkCmdEndRendering(cmd);
          record_shadow_map(frame, scene, ld.shadow, i, conditional, settings, stats);
          attachment_barrier(cmd);  // RT0 and stencil stored before the shadow map, loaded now
          vkCmdBeginRendering(cmd, &resume_lighting);
          set_viewport(cmd, w, h, DepthRange::world, reversed_z);
          bind_volumes();
          stats.shadow_maps += 1;
        }
        clear_stencil_on_wrap(i);
        if (conditional) begin_predicate(i);
        vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, stencil_ref(i));
        if (ld.mode == VolumeMode::marked) {
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_mark_in_lighting_pipeline);
          draw_volume(ld);
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_shade_pipeline[int(ld.mode)]);
        draw_volume(ld);
        if (conditional) ctx.cmd_end_conditional_rendering(cmd);
        if (const int32_t wl = weapon_light_index[i]; wl >= 0) {  // the same light over the weapon
          const LightDraw& wd = weapon_light_draws[wl];
          set_viewport(cmd, w, h, DepthRange::weapon, reversed_z);
          vkCmdSetScissor(cmd, 0, 1, &weapon_scissor);
          vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, light_shade_pipeline[int(wd.mode)]);
          draw_volume(wd);
          set_viewport(cmd, w, h, DepthRange::world, reversed_z);  // and the whole scissor again
          stats.weapon_lights += 1;
        }
      }
      vkCmdEndRendering(cmd);
      timestamp(2 * kPassLighting + 1);
      ran[kPassLighting] = true;
    }

    // --- tiled lights: two compute dispatches (an invocation per 16x16 tile culls the lights,
    // then 8x8 workgroups shade each pixel with its tile's lights), adding into RT0 ---
    VkImageLayout rt0_layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkPipelineStageFlags2 rt0_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkAccessFlags2 rt0_access = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    if (method == LightingMethod::tiled && light_count > 0) {
      timestamp(2 * kPassTiledLights);
      image_barrier(cmd, gbuffer[0].handle(), VK_IMAGE_ASPECT_COLOR_BIT, rt0_layout, VK_IMAGE_LAYOUT_GENERAL, rt0_stage,
                    rt0_access | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
      rt0_layout = VK_IMAGE_LAYOUT_GENERAL;
      rt0_stage = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
      rt0_access = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
      const TiledPush push = tiled_push(w, h, light_count);
      VkDescriptorSet sets[] = {frame_set, tiled_set};
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, tiled_pipeline_layout, 0, 2, sets, 0, nullptr);
      vkCmdPushConstants(cmd, tiled_pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      const uint32_t tiles = push.tiles_x * push.tiles_y;
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, tiled_cull_pipeline);
      vkCmdDispatch(cmd, (tiles + 63) / 64, 1, 1);
      VkMemoryBarrier2 masks{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
      masks.srcStageMask = masks.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
      masks.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
      masks.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
      VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      dep.memoryBarrierCount = 1;
      dep.pMemoryBarriers = &masks;
      vkCmdPipelineBarrier2(cmd, &dep);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, tiled_pipeline);
      vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
      stats.tiles = tiles;
      timestamp(2 * kPassTiledLights + 1);
      ran[kPassTiledLights] = true;
    }

    // --- output pass ---
    image_barrier(cmd, gbuffer[0].handle(), VK_IMAGE_ASPECT_COLOR_BIT, rt0_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  rt0_stage, rt0_access, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    image_barrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    timestamp(2 * kPassOutput);
    // Nothing on screen but the background (no geometry, no weapon, no sky): the output is one
    // colour, so the target is cleared to it instead of running the full-screen shader, which
    // costs as much as a full-screen light on lavapipe. Only for the sRGB offscreen target,
    // whose clear encodes the linear colour exactly as the shader's write does.
    const bool background_only = frame.opaque.empty() && frame.weapon.empty() && !frame.sky.enabled &&
                                 settings.view == GBufferView::final_image && output_pso == output_pipeline.get();
    VkRenderingAttachmentInfo out = color_attachment(
        target_view, background_only ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE,
        {{std::clamp(frame.background.x, 0.0f, 1.0f), std::clamp(frame.background.y, 0.0f, 1.0f),
          std::clamp(frame.background.z, 0.0f, 1.0f), 1.0f}});
    VkRenderingInfo oi = ri;
    oi.colorAttachmentCount = 1;
    oi.pColorAttachments = &out;
    oi.pDepthAttachment = nullptr;
    oi.pStencilAttachment = nullptr;
    vkCmdBeginRendering(cmd, &oi);
    if (!background_only) {
      set_viewport(cmd, w, h);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, output_pso);
      VkDescriptorSet osets[] = {frame_set, gbuffer_set, output_set};
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, output_pipeline_layout, 0, 3, osets, 0, nullptr);
      const auto view_mode = static_cast<uint32_t>(settings.view);
      vkCmdPushConstants(cmd, output_pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof view_mode, &view_mode);
      vkCmdDraw(cmd, 3, 1, 0, 0);
    }
    vkCmdEndRendering(cmd);
    timestamp(2 * kPassOutput + 1);
    ran[kPassOutput] = true;
    if (overlay && *overlay) (*overlay)(cmd);
    image_barrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target_final,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    return ran;
  }

  // The tiled and forward methods' light buffer: every light's LocalLightData (prepare_lights
  // made them) in frame order.
  void write_local_lights() {
    ensure_local_light_capacity(light_draws.size());
    auto* out = static_cast<shader::LocalLightData*>(local_light_buffer.mapped());
    for (std::size_t i = 0; i < light_draws.size(); ++i) out[i] = light_draws[i].push;
  }

  // The forward methods' light lists: which lights reach each draw (the world's parts, then
  // the weapon's, in draw order), a light's sphere against the part's world-space box; for
  // the multi-pass, the same pairs by light. Returns the number of pairs.
  uint32_t build_forward_lists(const FrameDescription& frame, const GpuScene& scene) {
    const std::size_t draws = frame.opaque.size() + frame.weapon.size();
    const std::size_t lights = frame.lights.size();
    forward_lists.assign(2 * draws, 0);
    per_light.assign(lights + 1, 0);
    for (std::size_t d = 0; d < draws; ++d) {
      const DrawPart& part = d < frame.opaque.size() ? frame.opaque[d] : frame.weapon[d - frame.opaque.size()];
      const GpuPrimitive& prim = scene.primitives()[part.primitive];  // validated
      Bounds local = prim.bounds;
      if (part.skinned_vertex_offset >= 0) {  // this frame's pose, not the bind pose
        local = Bounds{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(-std::numeric_limits<float>::max())};
        for (uint32_t v = 0; v < prim.vertex_count; ++v) {
          const glm::vec3& p = frame.skinned_vertices[std::size_t(part.skinned_vertex_offset) + v].position;
          local.min = glm::min(local.min, p);
          local.max = glm::max(local.max, p);
        }
      }
      glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
      for (int c = 0; c < 8; ++c) {
        const glm::vec3 corner(c & 1 ? local.max.x : local.min.x, c & 2 ? local.max.y : local.min.y,
                               c & 4 ? local.max.z : local.min.z);
        const glm::vec3 p = glm::vec3(part.world * glm::vec4(corner, 1.0f));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
      forward_lists[2 * d] = static_cast<uint32_t>(forward_lists.size());
      for (std::size_t l = 0; l < lights; ++l) {
        const LocalLight& light = frame.lights[l];
        if (!is_finite(light)) continue;  // not drawn (prepare_lights warns); a NaN would pair with every draw
        const glm::vec3 nearest = glm::clamp(light.position, lo, hi) - light.position;
        const float r = std::max(light.radius, 1e-4f);
        if (glm::dot(nearest, nearest) >= r * r) continue;
        forward_lists.push_back(static_cast<uint32_t>(l));
        per_light[l + 1] += 1;
      }
      forward_lists[2 * d + 1] = static_cast<uint32_t>(forward_lists.size()) - forward_lists[2 * d];
    }
    // By light: a counting sort keeps each light's draws in draw order.
    for (std::size_t l = 0; l < lights; ++l) per_light[l + 1] += per_light[l];
    light_first_draw = per_light;
    light_draw_list.resize(per_light[lights]);
    for (std::size_t d = 0; d < draws; ++d)
      for (uint32_t k = 0; k < forward_lists[2 * d + 1]; ++k)
        light_draw_list[per_light[forward_lists[forward_lists[2 * d] + k]]++] = static_cast<uint32_t>(d);
    ensure_forward_list_capacity(forward_lists.size());
    std::memcpy(forward_list_buffer.mapped(), forward_lists.data(), forward_lists.size() * sizeof(uint32_t));
    return static_cast<uint32_t>(light_draw_list.size());
  }

  // Everything recording indexes is checked here, before a command is recorded.
  void validate(const FrameDescription& frame, const GpuScene& scene) const {
    const std::size_t skinned = frame.skinned_vertices.size();
    if (!frame.skinned_prev_positions.empty() && frame.skinned_prev_positions.size() != skinned)
      throw Error("frame description: " + std::to_string(frame.skinned_prev_positions.size()) +
                  " previous skinned positions for " + std::to_string(skinned) + " skinned vertices");
    auto check = [&](const DrawPart& part, const char* list) {
      if (part.primitive >= scene.primitives().size() || part.material >= scene.material_count())
        throw Error(std::string("frame description: ") + list + " names primitive " + std::to_string(part.primitive) +
                    " / material " + std::to_string(part.material) + ", which the scene does not have");
      if (part.skinned_vertex_offset == kSceneVertices) return;
      const uint64_t end = uint64_t(int64_t(part.skinned_vertex_offset)) + scene.primitives()[part.primitive].vertex_count;
      if (part.skinned_vertex_offset < 0 || end > skinned || skinned == 0)
        throw Error(std::string("frame description: ") + list + " draws primitive " + std::to_string(part.primitive) +
                    " from skinned vertices " + std::to_string(part.skinned_vertex_offset) + ".." + std::to_string(end) +
                    " of " + std::to_string(skinned));
    };
    for (const DrawPart& part : frame.opaque) check(part, "opaque");
    for (const DrawPart& part : frame.weapon) check(part, "weapon");
    for (std::size_t i = 0; i < frame.decals.size(); ++i) {
      const Decal& decal = frame.decals[i];
      if (decal.material >= decal_kinds.size())
        throw Error("frame description: decal " + std::to_string(i) + " is of kind " + std::to_string(decal.material) +
                    ", and the renderer's decal set has " + std::to_string(decal_kinds.size()) +
                    (decal_kinds.empty() ? " (none was given: DeferredRenderer::set_decals)" : ""));
      const float det = glm::determinant(decal.box);
      if (!std::isfinite(det) || std::abs(det) < 1e-12f || !std::isfinite(decal.opacity))
        throw Error("frame description: decal " + std::to_string(i) +
                    " has a degenerate or non-finite box or opacity (determinant " + std::to_string(det) + ")");
    }
    for (const ShadowList& list : frame.shadow_lists)
      for (const DrawPart& part : list.parts) check(part, "a shadow list");
    // A shadow list carries its light's fade and offset: one light per list.
    std::vector<uint8_t> list_used(frame.shadow_lists.size(), 0);
    for (std::size_t i = 0; i < frame.lights.size(); ++i) {
      const int32_t list = frame.lights[i].shadow_list;
      if (list < 0 || list >= static_cast<int32_t>(list_used.size())) continue;
      if (list_used[list]++)
        throw Error("frame description: light " + std::to_string(i) + " names shadow list " + std::to_string(list) +
                    ", which another light already uses");
    }
    const SunShadow& sun = frame.sun_shadow;
    if (sun.count > kMaxCascades)
      throw Error("frame description: " + std::to_string(sun.count) + " sun cascades, at most " +
                  std::to_string(kMaxCascades));
    if (sun.count > 0 && sun.sun >= frame.suns.size())
      throw Error("frame description: sun shadow names sun " + std::to_string(sun.sun) + " of " +
                  std::to_string(frame.suns.size()));
    for (uint32_t c = 0; c < sun.count; ++c)
      for (const DrawPart& part : sun.parts[c]) check(part, "a sun cascade");
  }

  static shader::SkyData sky_data(const FrameDescription& frame) {
    shader::SkyData d{};
    d.zenith = glm::vec4(frame.sky.zenith, 0.0f);
    d.horizon = glm::vec4(frame.sky.horizon, 0.0f);
    d.ground = glm::vec4(frame.sky.ground, 0.0f);
    d.sun_direction = glm::vec4(0.0f, 1.0f, 0.0f, 2.0f);  // w > 1: no disc
    if (!frame.suns.empty() && frame.sky.sun_disc > 0.0f) {
      const DirectionalLight& sun = frame.suns[0];
      d.sun_direction = glm::vec4(-glm::normalize(sun.direction), std::cos(frame.sky.sun_disc));
      d.sun_color = glm::vec4(sun.color * sun.intensity, 0.0f);
    }
    return d;
  }

  // Reversed Z applied to the frame's projections; every matrix and inverse built from them
  // follows. (The copy is the reference mode's only per-frame extra on the CPU.)
  const FrameDescription& with_depth_convention(const FrameDescription& frame) {
    if (!reversed_z) return frame;
    reversed_frame = frame;
    View& v = reversed_frame.view;
    v.proj = reversed_z_projection(v.proj);
    v.weapon_proj = reversed_z_projection(v.weapon_proj);
    v.prev_view_proj = reversed_z_projection(v.prev_view_proj);
    v.prev_weapon_view_proj = reversed_z_projection(v.prev_weapon_view_proj);
    return reversed_frame;
  }

  FrameStats run(const FrameDescription& input, const GpuScene& scene, uint32_t w, uint32_t h, VkImage target,
                 VkImageView target_view, VkImageLayout target_final, VkPipeline output_pso, VkSemaphore wait,
                 VkSemaphore signal, const RendererSettings& settings) {
    validate(input, scene);
    const FrameDescription& frame = with_depth_convention(input);
    FrameStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    write_frame_data(frame, w, h, settings);
    write_skinned_vertices(frame);
    ensure_light_capacity(static_cast<uint32_t>(frame.lights.size()));
    ensure_method_pipelines(settings.lighting);
    ensure_shadow_map_size(settings);
    prepare_lights(frame, scene, settings.lighting, w, h);
    stats.lights_unshadowed = lights_unshadowed;
    stats.lights_non_finite = lights_non_finite;
    const bool forward = settings.lighting == LightingMethod::forward_single_pass ||
                         settings.lighting == LightingMethod::forward_multi_pass;
    if (forward || settings.lighting == LightingMethod::tiled) write_local_lights();
    if (settings.lighting == LightingMethod::tiled) {
      const TiledPush grid = tiled_push(w, h, static_cast<uint32_t>(frame.lights.size()));
      ensure_tile_mask_capacity(VkDeviceSize(grid.tiles_x) * grid.tiles_y * grid.mask_words * sizeof(uint32_t));
    }
    if (forward && !frame.lights.empty() && !frame.opaque.empty()) stats.forward_light_pairs = build_forward_lists(frame, scene);
    write_shadow_data(frame, settings);
    HALOGEN_VK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    HALOGEN_VK(vkBeginCommandBuffer(cmd, &begin));
    const std::array<bool, kPassCount> ran =
        record(frame, scene, w, h, target, target_view, target_final, output_pso, settings, stats);
    HALOGEN_VK(vkEndCommandBuffer(cmd));
    const auto t1 = std::chrono::steady_clock::now();

    VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    submit.waitSemaphoreCount = wait ? 1 : 0;
    submit.pWaitSemaphores = &wait;
    submit.pWaitDstStageMask = &wait_stage;
    submit.signalSemaphoreCount = signal ? 1 : 0;
    submit.pSignalSemaphores = &signal;
    VkFence f = fence;
    HALOGEN_VK(vkResetFences(ctx.device(), 1, &f));
    HALOGEN_VK(vkQueueSubmit(ctx.queue(), 1, &submit, fence));
    HALOGEN_VK(vkWaitForFences(ctx.device(), 1, &f, VK_TRUE, UINT64_MAX));
    const auto t2 = std::chrono::steady_clock::now();
    stats.cpu_record_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    stats.frame_ms = std::chrono::duration<double, std::milli>(t2 - t0).count();

    uint64_t ticks[2 * kPassCount]{};
    for (uint32_t p = 0; p < kPassCount; ++p) {
      PassStats ps;
      ps.name = kPassNames[p];
      ps.recorded = ran[p];
      if (ran[p] && timestamps) {
        if (vkGetQueryPoolResults(ctx.device(), timestamps, 2 * p, 2, sizeof(uint64_t) * 2, &ticks[2 * p],
                                  sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS)
          ps.gpu_ms = double(ticks[2 * p + 1] - ticks[2 * p]) * ctx.info().timestamp_period_ns * 1e-6;
      }
      stats.passes.push_back(ps);
    }

    if (ran_sun_reach) {
      uint64_t reach = 0;
      HALOGEN_VK(vkGetQueryPoolResults(ctx.device(), sun_reach_query, 0, 1, sizeof(uint64_t), &reach, sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      stats.cascades_skipped = reach == 0;
    }
    if (ran_sun_mark) {
      HALOGEN_VK(vkGetQueryPoolResults(ctx.device(), sun_query, 0, 1, sizeof(uint64_t), &stats.sun_marked_pixels,
                                       sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      stats.sun_stencil = true;
    }
    stats.lights_submitted = static_cast<uint32_t>(frame.lights.size());
    if (ran[kPassLightQuery]) {
      std::vector<uint64_t> samples(frame.lights.size());
      HALOGEN_VK(vkGetQueryPoolResults(ctx.device(), occlusion, 0, static_cast<uint32_t>(samples.size()),
                                       samples.size() * sizeof(uint64_t), samples.data(), sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      const bool conditional = settings.lighting == LightingMethod::stencil_volumes && settings.conditional_rendering &&
                               ctx.info().conditional_rendering && ctx.cmd_begin_conditional_rendering;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        LightStats ls;
        ls.queried = true;
        ls.lit_pixels = samples[i];
        ls.marked = light_draws[i].mode == VolumeMode::marked;
        ls.camera_inside = light_draws[i].mode == VolumeMode::inside;
        ls.shading_skipped = conditional && samples[i] == 0;
        ls.shadowed = light_draws[i].shadow >= 0;
        ls.shadow_strength = light_draws[i].shadow_strength;
        if (ls.shadowed && ls.shading_skipped) stats.shadow_maps_skipped += 1;
        stats.lights_lit_nothing += samples[i] == 0 ? 1 : 0;
        stats.pixels_shaded += samples[i];
        stats.lights.push_back(ls);
      }
    } else {
      stats.lights.resize(frame.lights.size());  // not queried: nothing known per light
    }
    return stats;
  }
};

DeferredRenderer::DeferredRenderer(const Context& ctx, const PipelineCache& cache, const RendererDesc& desc)
    : impl_(std::make_unique<Impl>(ctx, cache, desc)), width_(desc.width), height_(desc.height) {
  if (desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384)
    throw Error("renderer size " + std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                " is outside 1..16384");
  impl_->create_layouts();
  impl_->create_pipelines();
  impl_->create_targets(width_, height_);
  impl_->create_frame_resources();
  impl_->write_target_descriptors();
}

DeferredRenderer::~DeferredRenderer() {
  if (impl_) vkDeviceWaitIdle(impl_->ctx.device());
}

std::unique_ptr<GpuScene> DeferredRenderer::upload(const SceneAsset& asset) const {
  return std::make_unique<GpuScene>(impl_->ctx, asset, impl_->material_layout, impl_->material_sampler);
}

uint32_t shadow_map_size_of(uint32_t requested) {
  uint32_t size = 256;
  while (size < 4096 && size * 3 < requested * 2) size *= 2;  // past 1.5x the size: the next one
  return size;
}

uint32_t shadow_kernel_width(uint32_t taps) {
  return std::clamp(static_cast<uint32_t>(std::lround(std::sqrt(double(taps)))), 1u, 4u);
}

FrameStats DeferredRenderer::render(const FrameDescription& frame, const GpuScene& scene) {
  return impl_->run(frame, scene, width_, height_, impl_->output.handle(), impl_->output.view(),
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, impl_->output_pipeline, VK_NULL_HANDLE, VK_NULL_HANDLE,
                    settings_);
}

FrameStats DeferredRenderer::render_to(const FrameDescription& frame, const GpuScene& scene,
                                       const ExternalTarget& target) {
  if (!impl_->output_external_pipeline)
    throw Error("render_to() needs RendererDesc::external_format set when the renderer is made");
  impl_->overlay = &target.overlay;
  struct Reset {
    Impl* impl;
    ~Reset() { impl->overlay = nullptr; }
  } reset{impl_.get()};
  return impl_->run(frame, scene, width_, height_, target.image, target.view, target.final_layout,
                    impl_->output_external_pipeline, target.wait, target.signal, settings_);
}

HostImage DeferredRenderer::read_output() const {
  HostImage image;
  image.width = width_;
  image.height = height_;
  image.channels = 4;
  image.type = PixelType::u8;
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * 4;
  Buffer readback(impl_->ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  impl_->ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {width_, height_, 1};
    vkCmdCopyImageToBuffer(cmd, impl_->output.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1,
                           &copy);
  });
  image.pixels.resize(size);
  std::memcpy(image.pixels.data(), readback.mapped(), size);
  return image;
}

HostImage DeferredRenderer::read_gbuffer(uint32_t target) {
  if (target >= kGBufferTargets) throw Error("read_gbuffer: no render target " + std::to_string(target));
  const Image& rt = impl_->gbuffer[target];
  HostImage image;
  image.width = width_;
  image.height = height_;
  // The talk's targets are all 32 bits per texel (RT1 two f16); the reference mode's RT0 is four
  // f16 and its RT1 two f32.
  const bool ref = impl_->reference;
  image.channels = target == 1 ? 2 : 4;
  image.type = target == 1 ? (ref ? PixelType::f32 : PixelType::f16) : (target == 0 && ref ? PixelType::f16 : PixelType::u8);
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * image.bytes_per_pixel();
  Buffer readback(impl_->ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  // After a frame RT0 and RT1..RT3 are all in SHADER_READ_ONLY_OPTIMAL (see record()).
  impl_->ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, rt.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {width_, height_, 1};
    vkCmdCopyImageToBuffer(cmd, rt.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &copy);
    image_barrier(cmd, rt.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  image.pixels.resize(size);
  std::memcpy(image.pixels.data(), readback.mapped(), size);
  return image;
}

std::vector<float> DeferredRenderer::read_depth() {
  const VkFormat format = impl_->depth_format;
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * 4;  // D24 copies as 32-bit texels, D32 as float
  Buffer readback(impl_->ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  impl_->ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    // Every frame leaves depth in the lighting layout (see record()).
    image_barrier(cmd, impl_->depth.handle(), impl_->depth.aspect(), kLightingDepthLayout,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
    copy.imageExtent = {width_, height_, 1};
    vkCmdCopyImageToBuffer(cmd, impl_->depth.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1,
                           &copy);
    image_barrier(cmd, impl_->depth.handle(), impl_->depth.aspect(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  kLightingDepthLayout, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  std::vector<float> depth(std::size_t(width_) * height_);
  const auto* texels = static_cast<const uint32_t*>(readback.mapped());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (format == VK_FORMAT_D24_UNORM_S8_UINT) {
      depth[i] = float(texels[i] & 0xFFFFFFu) / float(0xFFFFFF);
    } else {
      std::memcpy(&depth[i], &texels[i], 4);
    }
  }
  return depth;
}

std::vector<uint16_t> DeferredRenderer::read_cascade_map() {
  const VkDeviceSize size = VkDeviceSize(kShadowSize) * kShadowSize * sizeof(uint16_t);
  Buffer readback(impl_->ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  const VkImage map = impl_->cascade_map.handle();
  impl_->ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, map, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
    copy.imageExtent = {kShadowSize, kShadowSize, 1};
    vkCmdCopyImageToBuffer(cmd, map, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &copy);
    image_barrier(cmd, map, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  std::vector<uint16_t> texels(std::size_t(kShadowSize) * kShadowSize);
  std::memcpy(texels.data(), readback.mapped(), size);
  return texels;
}

void DeferredRenderer::set_decals(const DecalSet& set) {
  if (set.kinds.empty() || set.size == 0) throw Error("decal set: no kinds");
  if (set.kinds.size() > 256) throw Error("decal set: " + std::to_string(set.kinds.size()) + " kinds, at most 256");
  impl_->upload_decals(set);
}

void DeferredRenderer::resize(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0 || (width == width_ && height == height_)) return;
  vkDeviceWaitIdle(impl_->ctx.device());
  width_ = width;
  height_ = height;
  impl_->create_targets(width, height);
  impl_->write_target_descriptors();
}

std::size_t DeferredRenderer::gbuffer_bytes() const {
  return std::size_t(width_) * height_ * 4 * (kGBufferTargets + 1);
}

}  // namespace halogen::render
