// Core: what the pass modules share (render/src/passes/). The G-buffer, depth and output targets,
// the samplers and descriptor layouts every pass binds, the per-frame view and per-draw buffers
// (set 0 of every pass), the lighting inputs set (set 1 of the light passes and the output), the
// command helpers that draw DrawParts, and `frame`: the frame being recorded. DeferredRenderer
// owns one Core and the modules, which each hold a reference to it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/context.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/frame.h"
#include "halogen/render/frame_graph.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/gpu_scene.h"
#include "halogen/render/light_volumes.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/pipelines.h"
#include "halogen/render/render_pass.h"
#include "halogen/render/shared/bindings.h"
#include "halogen/render/shared/shader_interface.h"

namespace halogen::render {

// RT0 and RT1 in the talk's packing; the reference mode's are RGBA16F and RG32F (gbuffer_encoding.h).
constexpr VkFormat kAccumulationFormat = VK_FORMAT_R8G8B8A8_SRGB;  // RT0
constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16_SFLOAT;        // RT1
constexpr VkFormat kReferenceAccumulationFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kReferenceNormalFormat = VK_FORMAT_R32G32_SFLOAT;
constexpr VkFormat kReferenceDepthFormat = VK_FORMAT_D32_SFLOAT_S8_UINT;
constexpr VkFormat kMotionSpecFormat = VK_FORMAT_R8G8B8A8_UNORM;  // RT2
constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;       // RT3
constexpr VkFormat kOutputFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr uint32_t kGBufferTargets = 4;
constexpr VkFormat kShadowFormat = VK_FORMAT_D16_UNORM;  // "Max 1024x1024xD16 shadow map"
constexpr uint32_t kShadowSize = 1024;                   // the sun's cascade map; the local map's default
static_assert(3 * kCubeShadowTile <= kShadowSize && 2 * kCubeShadowTile <= kShadowSize);
static_assert(2 * kCascadeSize == kShadowSize);  // the sun's 2x2 cascade tiles fill one map

// Stencil after the geometry and weapon passes: kDecalReceiverStencil where a decal may land
// (static world surfaces), 0 elsewhere (kDrawNoDecals parts, the weapon, the sky). The light
// passes clear it and reuse it for light marking: 1 marks sun-reachable pixels (the sun
// pre-pass), 2..255 name the local light that marked a pixel; wrapping clears the stencil.
// Multisampled (MSAA), bit 7 is the edge bit the msaa_edges pass sets on pixels whose samples
// differ and every later stencil write leaves alone: light values then run 2..127, and the
// in-frame clears become draws that reset the low seven bits (Core::reset_stencil).
constexpr uint32_t kDecalReceiverStencil = 1;
constexpr uint32_t kSunStencilRef = 1;
constexpr uint32_t kStencilRefs = 254;
constexpr uint32_t kEdgeStencil = 0x80;
// Every pipeline on the geometry pass's vertex shaders (geometry, shadow, forward multi-pass,
// transparent) reads the draw's index from push constant offset 0 (draw_index.glsl says why);
// a pass's own push constants follow it.
constexpr uint32_t kDrawIndexPushBytes = sizeof(uint32_t);
inline void push_draw_index(VkCommandBuffer cmd, VkPipelineLayout layout, uint32_t draw) {
  vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof draw, &draw);
}

// The local light buffer in windows of this many lights, each bound as a uniform buffer by the
// tiled method (bindings.h HALOGEN_LIGHT_WINDOW).
constexpr std::size_t kLightWindow = HALOGEN_LIGHT_WINDOW;
constexpr VkDeviceSize kLightWindowBytes = kLightWindow * sizeof(shader::LocalLightData);
static_assert(kLightWindowBytes == 16384 && kLightWindow % 32 == 0);  // the minimum maxUniformBufferRange; whole mask words

// Depth is read (tested and sampled) while stencil is written during the light passes.
constexpr VkImageLayout kLightingDepthLayout = VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL;

// One T per frame in flight: what a frame writes on the CPU, or the device writes for the CPU
// to read back, while that frame may still run (host-visible buffers, the descriptor sets that
// name them, query pools, predicates). `*` and `->` give the slot of the frame being recorded
// (Core::slot); a slot is written again only after its previous frame's fence (DeferredRenderer
// waits for it before preparing the next frame in that slot).
template <class T>
class PerFrame {
 public:
  explicit PerFrame(const uint32_t& slot) : slot_(slot) {}
  T& operator*() { return items_[slot_]; }
  const T& operator*() const { return items_[slot_]; }
  T* operator->() { return &items_[slot_]; }
  const T* operator->() const { return &items_[slot_]; }
  T& operator[](uint32_t slot) { return items_[slot]; }

 private:
  const uint32_t& slot_;
  std::array<T, kMaxFramesInFlight> items_{};
};

// How a light's volume is drawn, decided per light on the CPU.
enum class VolumeMode { marked, unmarked, inside };

// One local light, prepared on the CPU (LightList): how its volume is drawn and its push constants.
struct LightDraw {
  VolumeMode mode = VolumeMode::marked;
  bool cone = false;
  int32_t shadow = -1;  // shadow list index when this light renders a shadow map this frame
  float shadow_strength = 0.0f;
  shader::LocalLightData push{};
};

class LocalLighting;

// The frame being recorded: its description, the lights prepared for it, and its graph's
// resources. Filled by DeferredRenderer each frame before the modules add their passes.
struct FrameState {
  const FrameDescription* desc = nullptr;
  const GpuScene* scene = nullptr;
  const RendererSettings* settings = nullptr;
  FrameStats* stats = nullptr;
  LocalLighting* method = nullptr;  // the settings' lighting method
  uint32_t w = 0, h = 0;
  bool has_geometry = false;
  uint32_t light_count = 0;  // the frame's local lights, 0 without geometry (nothing to light)
  std::vector<LightDraw> lights;  // per frame light, in order (LightList)
  // Which lights (indices into `lights`) the stencil volumes shade and which the tiled pass
  // shades this frame: all of them for those methods, the adaptive method's split, and empty
  // for the others or without geometry.
  std::vector<uint32_t> volume_lights, tiled_lights;
  // Graph resources of the frame.
  std::array<ResourceId, kGBufferTargets> gbuffer{};
  ResourceId depth = 0, display = 0, cascade_map = 0, predicates = 0, sun_predicate = 0;
  // The 1x G-buffer and depth that post-processing, the output, the particles' depth reads and
  // the readbacks see: the multisampled targets' resolves (Core::resolved), or at one sample
  // the targets themselves (the same ids as gbuffer and depth).
  std::array<ResourceId, kGBufferTargets> resolved{};
  ResourceId resolved_depth = 0;
  // The image the window shows: the display itself, or (dynamic resolution) the caller's
  // larger image the upscale pass blits the display onto, and its size.
  ResourceId present = 0;
  VkImage present_image = VK_NULL_HANDLE;
  uint32_t present_w = 0, present_h = 0;
  // The display image: the offscreen output, the caller's, or the upscale pass's.
  VkImageView display_view = VK_NULL_HANDLE;
  bool offscreen = true;
  bool post_writes_display = false;  // post-processing is on: the post pass writes the display, not the output pass
  const std::function<void(VkCommandBuffer)>* overlay = nullptr;
};

// The depth-range split: world geometry and light volumes in [kWeaponDepthEnd, 1], the weapon
// in [0, kWeaponDepthEnd]; full-screen triangles on the far plane use the whole range. With
// reversed Z (the reference mode) the near end is 1: the world in [0, 1 - kWeaponDepthEnd],
// the weapon above it.
enum class DepthRange { full, world, weapon };

// What a loop of DrawPart draws has bound, so that it rebinds only what changes.
struct DrawBindings {
  VkPipeline pipeline = VK_NULL_HANDLE;
  uint32_t material = UINT32_MAX;
  int vertices = 0;   // bind_part_vertices' `bound`
  int mirrored = -1;  // the front face set: 0 counter-clockwise, 1 clockwise, -1 not yet
};

OwnedDescriptorSetLayout make_set_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayoutBinding> b);
// The first `count` of `b` (a layout whose last bindings exist only in some configurations:
// lavapipe reads every binding of a bound set, so none may be left unwritten).
OwnedDescriptorSetLayout make_set_layout(const Context& ctx, const VkDescriptorSetLayoutBinding* b, uint32_t count);
OwnedPipelineLayout make_pipeline_layout(const Context& ctx, std::initializer_list<VkDescriptorSetLayout> sets,
                                         uint32_t push_bytes,
                                         VkShaderStageFlags push_stages = VK_SHADER_STAGE_VERTEX_BIT |
                                                                          VK_SHADER_STAGE_FRAGMENT_BIT);
OwnedSampler make_sampler(const Context& ctx, VkFilter filter, VkSamplerAddressMode address, bool mips);
VkRenderingAttachmentInfo color_attachment(VkImageView view, VkAttachmentLoadOp load, VkClearColorValue clear);
// A render pass instance over one colour target of w x h (`load`, cleared to `clear`), with
// its viewport: the full-screen passes into images of their own (resolves, post, output).
void begin_color_target(VkCommandBuffer cmd, VkImageView view, uint32_t w, uint32_t h, VkAttachmentLoadOp load,
                        VkClearColorValue clear = {});
VkRenderingAttachmentInfo depth_attachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                           VkAttachmentStoreOp store, float clear_depth = 1.0f);
// Orders attachment writes of one render pass instance before the next instance's loads and
// writes of the same attachments, inside one graph pass (a shadow map interrupting the lighting).
void attachment_barrier(VkCommandBuffer cmd);
// Viewport over the whole w x h target with the depth range of `range`, and the full scissor.
void set_viewport(VkCommandBuffer cmd, uint32_t w, uint32_t h, DepthRange range = DepthRange::full,
                  bool reversed = false);
bool is_finite(const LocalLight& l);
// Why a lighting method's own pass has nothing to do this frame.
const char* idle_lights_reason(const FrameState& f, bool active_method);
constexpr VkShaderStageFlags kVertexFragment = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

// A lighting draw's pipelines, one per rate it may shade a multisampled G-buffer at
// (Core::make_rate_pipelines, draw_at_rates; MsaaLighting). At one sample only `pixel`.
struct RatePipelines {
  OwnedPipeline pixel;         // once per pixel the edge pass left unmarked (`<shader>_msp`: at the centre)
  OwnedPipeline sample;        // each sample of the marked pixels (`<shader>_ms`)
  OwnedPipeline talk;          // every pixel once, looping over its samples (`<shader>_mst`; null without post depth coverage)
  OwnedPipeline every_sample;  // every sample (`<shader>_ms`, the edge bit not tested)
};

class Core {
 public:
  Core(const Context& ctx, const PipelineCache& cache, const RendererDesc& desc);

  const Context& ctx;
  const PipelineCache& cache;
  RendererDesc desc;
  // The G-buffer precision (RendererDesc::precision): the talk's packing, or the reference
  // mode's formats with reversed Z. Shaders see it as specialization constant 0.
  bool reference;
  bool reversed_z;
  VkFormat accumulation_format, normal_format, depth_format;
  float far_depth;  // what depth is cleared to
  // MSAA (RendererDesc::samples): the G-buffer's and depth-stencil's samples per pixel. Every
  // pipeline drawing into them takes `sample_bits`, and a shader reading them its `_ms` variant
  // (gbuffer_reader). Above 1 the frame resolves them into `resolved`/`resolved_depth`.
  uint32_t samples = 1;
  VkSampleCountFlagBits sample_bits = VK_SAMPLE_COUNT_1_BIT;
  bool multisampled() const { return samples > 1; }
  // Multisampled, the final image is resolved after the tone map this frame
  // (RendererSettings::msaa_resolve_after_tone_map): the output and post passes read RT0's samples.
  bool resolves_after_tone_map() const { return multisampled() && frame.settings->msaa_resolve_after_tone_map; }
  // Multisampled, the tiled method is built: the device stores to multisampled images
  // (DeviceInfo::storage_image_multisample), which RT0 is then (tiled_lights.glsl).
  bool tiled_msaa() const { return multisampled() && ctx.info().storage_image_multisample; }
  // `shader` (e.g. "local_light.frag"), or at more than one sample its variant reading the
  // multisampled G-buffer per sample ("local_light_ms.frag": HALOGEN_MSAA, gbuffer_set.glsl).
  std::string gbuffer_reader(const std::string& shader) const;
  // Light values per stencil wrap (254, or 126 beside the edge bit) and light k's value.
  uint32_t stencil_refs() const { return multisampled() ? 126 : kStencilRefs; }
  uint32_t stencil_ref(std::size_t light) const { return static_cast<uint32_t>(light % stencil_refs()) + 2; }
  // The write mask of every stencil mark made in the light passes: all bits, or all but the edge bit.
  uint32_t light_stencil_mask() const { return multisampled() ? 0x7Fu : 0xFFu; }
  // A lighting draw's pipelines (RatePipelines), `d` with its 1x fragment shader and stencil
  // test; multisampled, the edge bit is added to the test of `pixel` and `sample` (compare mask
  // 0x80 where `d` has none) and left out of `talk`'s and `every_sample`'s.
  RatePipelines make_rate_pipelines(GraphicsPipelineDesc d) const;
  // Draws a lighting draw at the rates the frame's MsaaLighting asks for: binds each pipeline,
  // sets the stencil reference (`reference`, with the edge bit for the edge pixels' samples) and
  // calls draw(per_sample): at one sample `pixel` once; multisampled `edges` `pixel` then
  // `sample`, `talk` and `every_sample` their own one.
  template <class Draw>
  void draw_at_rates(VkCommandBuffer cmd, const RatePipelines& p, uint32_t reference, Draw&& draw) const {
    const auto at = [&](VkPipeline pipeline, uint32_t ref, bool per_sample) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
      vkCmdSetStencilReference(cmd, VK_STENCIL_FACE_FRONT_AND_BACK, ref);
      draw(per_sample);
    };
    const MsaaLighting scheme = multisampled() ? frame.settings->msaa_lighting : MsaaLighting::edges;
    if (scheme == MsaaLighting::talk) return at(p.talk, reference, false);
    if (scheme == MsaaLighting::every_sample) return at(p.every_sample, reference, true);
    at(p.pixel, reference, false);
    if (multisampled()) at(p.sample, reference | kEdgeStencil, true);
  }
  // Multisampled: clears the low seven stencil bits of the whole target, keeping the edge bit, in
  // a render pass instance with RT0 attached (`with_rt0`) or depth-stencil only; the stencil
  // reference is left 0. At one sample the callers clear instead (load op, vkCmdClearAttachments).
  void reset_stencil(VkCommandBuffer cmd, bool with_rt0) const;

  OwnedSampler material_sampler;
  OwnedSampler point_sampler;
  OwnedSampler decal_sampler;   // trilinear, clamped: a decal's image never wraps at its edges
  OwnedSampler shadow_sampler;  // depth compare, each tap a hardware 2x2 PCF; outside the map is lit
  OwnedDescriptorSetLayout frame_layout;     // set 0: ViewData UBO, DrawData SSBO, lights, forward lists
  OwnedDescriptorSetLayout material_layout;  // set 1 (geometry): MaterialData + 5 textures
  OwnedDescriptorSetLayout gbuffer_layout;   // set 1 (lighting): RT1, RT2, RT3, depth, shadows, sun
  OwnedPipelineLayout geometry_pipeline_layout;
  OwnedPipelineLayout light_pipeline_layout;  // sky, sun, local lights: LocalLightData push constants
  OwnedDescriptorPool pool;

  std::array<Image, kGBufferTargets> gbuffer;
  Image depth;
  Image output;
  // The 1x images of a multisampled frame (the targets themselves at one sample): what
  // post-processing, the output and the readbacks read.
  const Image& resolved(uint32_t target) const { return multisampled() ? resolved_[target] : gbuffer[target]; }
  const Image& resolved_depth() const { return multisampled() ? resolved_depth_ : depth; }

  // Frames in flight (RendererDesc::frames_in_flight) and the slot of the frame being recorded.
  uint32_t frames_in_flight = 1;
  uint32_t slot = 0;
  // Runs `fn` once per frame slot with `slot` set to it (module constructors, descriptor writes
  // after the targets change); `slot` is restored after.
  template <class F>
  void for_each_slot(F&& fn) {
    const uint32_t current = slot;
    for (slot = 0; slot < frames_in_flight; ++slot) fn();
    slot = current;
  }

  // What each frame in flight writes: the view block, the per-draw matrices, the local lights'
  // data, the skinned vertices, and the two sets that name them.
  struct PerFrameData {
    VkDescriptorSet frame_set = VK_NULL_HANDLE;
    VkDescriptorSet gbuffer_set = VK_NULL_HANDLE;
    VkDescriptorSet resolved_set = VK_NULL_HANDLE;  // multisampled: the lighting layout over the resolves
    Buffer view_buffer;
    Buffer draw_buffer;
    std::size_t draw_capacity = 0;
    Buffer local_light_buffer;  // LocalLightData per light (set 0, binding 2): tiled and forward
    VkDeviceSize local_light_capacity = 0;
    // Skinned DrawParts: the frame's skinned vertices, then their previous positions.
    Buffer skinned_buffer;
    VkDeviceSize skinned_capacity = 0;
    VkDeviceSize skinned_prev_offset = 0;
  };
  PerFrame<PerFrameData> per_frame{slot};
  VkDescriptorSet frame_set() const { return per_frame->frame_set; }      // set 0 of every pass
  VkDescriptorSet gbuffer_set() const { return per_frame->gbuffer_set; }  // set 1 of the light passes
  // The lighting layout naming the 1x images (resolved): set 1 of post-processing, the output,
  // the particles and set 3 of the transparents. gbuffer_set() at one sample.
  VkDescriptorSet resolved_set() const { return multisampled() ? per_frame->resolved_set : per_frame->gbuffer_set; }
  // Runs fn(set) for the slot's lighting set and, multisampled, its resolved set: the shadow and
  // sun bindings both name.
  template <class F>
  void for_each_lighting_set(F&& fn) const {
    fn(per_frame->gbuffer_set);
    if (multisampled()) fn(per_frame->resolved_set);
  }
  const Buffer& local_light_buffer() const { return per_frame->local_light_buffer; }

  FrameState frame;  // the frame being recorded

 private:
  std::array<Image, kGBufferTargets> resolved_;
  Image resolved_depth_;
  std::array<OwnedPipeline, 2> reset_stencil_;  // [with_rt0]

 public:

  // Every G-buffer pipeline through here: the precision as specialization constant 0 (others the
  // caller sets stay), and the depth test flipped for reversed Z on the G-buffer's depth (shadow
  // maps keep the standard convention).
  OwnedPipeline make_pipeline(GraphicsPipelineDesc d) const;
  VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
  void write_buffer_descriptor(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, const Buffer& buffer,
                               VkDeviceSize range) const;
  void write_image_descriptor(VkDescriptorSet set, uint32_t binding, VkDescriptorType type, VkSampler sampler,
                              VkImageView view, VkImageLayout layout) const;
  // A set of the frame layout: binding 0 the slot's view, binding 1 the per-draw array `per_draw`.
  void write_frame_set(VkDescriptorSet set, const Buffer& per_draw) const;
  // Grows the storage buffer bound at (set, binding) to at least `bytes` (doubling, so a growing
  // frame reallocates rarely) and points the descriptor at the new one.
  // `extra_usage`: other VkBufferUsageFlags beside STORAGE (the local lights are also read as
  // uniform-buffer windows).
  void grow_storage_buffer(Buffer& buffer, VkDeviceSize& capacity, VkDeviceSize bytes, bool host_visible,
                           VkDescriptorSet set, uint32_t binding, VkBufferUsageFlags extra_usage = 0);
  void ensure_local_light_capacity(std::size_t lights);
  void create_targets(uint32_t w, uint32_t h);
  // Points the G-buffer bindings of the slot's lighting set (and resolved set) at the current targets.
  void write_target_descriptors();

  // Per frame: the view block and per-draw matrices, and the skinned vertices.
  void write_frame_data(const FrameDescription& frame, uint32_t w, uint32_t h, const RendererSettings& settings);
  void write_skinned_vertices(const FrameDescription& frame);

  // The scene's vertex (binding 0) and index buffers, and `set` as set 0 of `layout`: what
  // every pass drawing DrawParts starts with.
  void bind_scene(VkCommandBuffer cmd, const GpuScene& scene, VkPipelineLayout layout, VkDescriptorSet set) const;
  // Binds the vertex stream `part` reads (the scene's, or the frame's skinned vertices, with
  // their previous positions at binding 1 when `with_prev`) unless it is bound already
  // (`bound`: -1 nothing, 0 scene, 1 skinned); returns the vertex offset of its draw.
  int32_t bind_part_vertices(VkCommandBuffer cmd, const GpuScene& scene, const DrawPart& part,
                             const GpuPrimitive& prim, bool with_prev, int& bound) const;
  // Binds `pso`, the material's set (set 1 of `layout`) and the part's winding unless they are
  // bound already. A mirrored world transform (negative determinant) turns the mesh's
  // counter-clockwise front faces clockwise on screen (glTF: "the determinant of the node's
  // global transform defines the winding order").
  void bind_draw(VkCommandBuffer cmd, DrawBindings& bound, VkPipeline pso, VkPipelineLayout layout,
                 const GpuScene& scene, uint32_t material, const glm::mat4& world) const;
  // Binds the frame set and the lighting set (sets 0 and 1 of light_pipeline_layout).
  void bind_lighting_sets(VkCommandBuffer cmd) const;
  // Begins a render pass instance over RT0 (loaded) with depth read-only and `stencil` (null:
  // none) as the stencil attachment: what the forward lights, the sun's reach and the lighting
  // passes render into.
  void begin_rt0_pass(VkCommandBuffer cmd, const VkRenderingAttachmentInfo* stencil) const;
  VkRenderingAttachmentInfo depth_read() const;
  // A render pass instance over the four G-buffer targets (loaded) and `depth_stencil`: the
  // weapon (depth written) and decal (depth read-only) passes.
  void begin_gbuffer_load(VkCommandBuffer cmd, const VkRenderingAttachmentInfo& depth_stencil) const;
  // A full-screen triangle on the far plane, depth GREATER (geometry only), additive into RT0 with
  // the lighting sets: the sun's and the full-screen lights' pipelines start from it (the 1x
  // fragment shader as given: make_rate_pipelines or gbuffer_reader pick the variants).
  GraphicsPipelineDesc fullscreen_light_desc(const char* fragment_shader) const;
  // The lighting pass's render pass instance over RT0 and the depth-stencil: the stencil cleared
  // at its start, or loaded when it resumes after a shadow map (the light values must stay
  // unique until the next wrap). Stored either way: a shadow map may interrupt it.
  void begin_lighting(VkCommandBuffer cmd, bool clear_stencil) const;
  uint32_t conditional_rendering() const { return ctx.info().conditional_rendering && ctx.cmd_begin_conditional_rendering; }
  void begin_conditional(VkCommandBuffer cmd, VkBuffer buffer, VkDeviceSize offset) const;
  // Copies queries [first, first + count) of `pool` into `buffer`, one uint32 each, for
  // conditional rendering (the graph orders the copy before the predicates are read).
  void copy_queries(VkCommandBuffer cmd, VkQueryPool pool, uint32_t first, uint32_t count, VkBuffer buffer) const;
  OwnedQueryPool make_query_pool(VkQueryType type, uint32_t count, VkQueryPipelineStatisticFlags statistics = 0) const;
  // Pipeline statistics queries count these two (in this order in a result: vertex, fragment).
  static constexpr VkQueryPipelineStatisticFlags kObservedStatistics =
      VK_QUERY_PIPELINE_STATISTIC_VERTEX_SHADER_INVOCATIONS_BIT | VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT;
  bool observes() const { return ctx.info().pipeline_statistics; }
  // Results [first, first + count) of a kObservedStatistics pool: {vertex, fragment} invocations each.
  std::vector<std::array<uint64_t, 2>> read_statistics(VkQueryPool pool, uint32_t first, uint32_t count) const;
};

}  // namespace halogen::render
