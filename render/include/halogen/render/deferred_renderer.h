// DeferredRenderer: the Killzone 2 frame. Owns the G-buffer, the pipelines and the per-frame
// buffers; consumes a FrameDescription and a GpuScene; writes the final image either to its
// own offscreen target (headless, read back with read_output()) or to a caller's image
// (a swapchain image, see Window).
//
// Each frame is a graph of pass modules (frame_graph.h, render_pass.h; docs/RENDERING.md "The
// frame graph and its passes"), in the talk's order; passes without work or without a reader
// are culled, and FrameStats::passes says which ran, which were culled and why:
//   geometry      fill the four render targets + D24S8 (world depth in [kWeaponDepthEnd, 1]); RT0
//                 starts as ambient + emissive, its alpha the intensity; stencil marks decal receivers
//   weapon        the view-model with its own projection into depths [0, kWeaponDepthEnd]
//   forward_lights  forward multi-pass only: each object again per light
//   decals        box volumes blend albedo (and normal, specular) into the G-buffer and fix RT0's
//                 pre-baked light through the intensity channel; depth is never written
//   light_query   local lights: stencil marks and occlusion queries
//   sun_reach     the sun pre-pass's test, counted: predicates the cascades
//   sun_shadow    the sun's cascaded shadow maps, 2x2 tiles of one 1024x1024 D16 map
//   lighting      sky on pixels without geometry; sun: a stencil pre-pass marks pixels with sun
//                 occlusion > 0, then a full-screen triangle at the far plane (depth GREATER:
//                 geometry only) shades the marked ones; then the local lights under conditional
//                 rendering (a light reaching the weapon again with its volume in the weapon's
//                 projection and depth range); all additive into RT0
//   tiled_lights  tiled method only: two compute dispatches
//   output        RT0 decoded from [0..2] to the display image
//   overlay       render_to()'s callback (the debug UI)
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>
#include <string>

#include "halogen/render/decal_set.h"
#include "halogen/render/frame.h"
#include "halogen/render/gpu_resources.h"
#include "halogen/render/gpu_scene.h"
#include "halogen/render/host_image.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

class Context;
class PipelineCache;
class PassModule;

// What the output pass shows: the final image, or one G-buffer channel (the debug view).
enum class GBufferView : uint32_t {
  final_image = 0,
  albedo,          // RT3 rgb
  normals,         // RT1, rebuilt z, mapped to [0, 1]
  spec_power,      // RT2 b (log2(p) / 10.5)
  spec_intensity,  // RT2 a
  motion,          // RT2 rg (0.5 = still)
  depth,           // linearised view depth
  sun_occlusion,   // RT3 a
  intensity,       // RT0 a: luminance of the accumulation / 2
  cascades,        // the sun shadow cascade each pixel reads (red, green, blue, yellow), over albedo
  count
};
const char* gbuffer_view_name(GBufferView view);

// How local lights are shaded (docs/RENDERING.md, "Lighting methods"). The default is the
// talk's; the others are the comparison it makes (forward single- and multi-pass, a
// full-screen pass per light) and the modern answer (tiled deferred in a compute shader),
// measured side by side in bench/render/light_scaling_bench. The methods other than the
// talk's and full-screen do not render local lights' shadow maps: they shade every light
// unshadowed (FrameStats::lights_unshadowed counts the shadowed ones) and skip the weapon's
// second light draw (they light it with the world).
enum class LightingMethod : uint8_t {
  // Per light: its volume stencil-marks the lit pixels and counts them with an occlusion
  // query; conditional rendering skips the shading (and shadow map) of lights that lit nothing.
  stencil_volumes,
  // Per light a full-screen pass (no volume, stencil, query or conditional rendering).
  full_screen,
  // One compute dispatch after the G-buffer: lights culled per 16x16 tile against the box of
  // the tile's pixels, the G-buffer read once per pixel for all the tile's lights.
  tiled,
  // The geometry pass shades, per object, every light whose sphere reaches the object's
  // bounds, in one loop (the G-buffer is still written for the sun, decals and debug views).
  forward_single_pass,
  // After the geometry pass, each object is drawn again per light that reaches it, depth
  // EQUAL, added into the accumulation.
  forward_multi_pass,
  // Chosen per frame from the frame's own lights: with at most
  // RendererSettings::adaptive_tiled_above of them, stencil_volumes; with more, the lights that
  // render a shadow map this frame through stencil volumes (their shadow maps as the talk's) and
  // every other light through the tiled compute pass. FrameStats::lights_tiled records the split.
  adaptive,
  count
};
const char* lighting_method_name(LightingMethod method);

// MSAA (RendererDesc::samples above 1): how the lighting passes (local lights, the sun) shade
// a multisampled G-buffer (docs/RENDERING.md "MSAA").
enum class MsaaLighting : uint8_t {
  // Each pixel whose samples agree once, each sample of the pixels the edge pass marked on its
  // own (two draws per light, split by the stencil's edge bit).
  edges,
  // The talk's: every pixel once, its shader reading, lighting and averaging each of its samples
  // the light's tests passed (the sample mask after them: VK_EXT_post_depth_coverage; a device
  // without it refuses the scheme).
  talk,
  // Every sample on its own: the reference the other two are measured against.
  every_sample,
  count
};
const char* msaa_lighting_name(MsaaLighting scheme);

// Optimisation switches. The defaults are the talk's method but for the local lights' method
// (adaptive: the talk's volumes for a few lights and for every shadowed one, the tiled pass for
// the rest, docs/BENCHMARKS.md "Adaptive lighting"); turning one off gives the comparison point
// a benchmark needs.
struct RendererSettings {
  LightingMethod lighting = LightingMethod::adaptive;
  // adaptive: the frame's light count above which the unshadowed lights go to the tiled pass
  // (docs/BENCHMARKS.md "Adaptive lighting": where tiled overtakes volumes on lavapipe).
  uint32_t adaptive_tiled_above = 8;
  // stencil_volumes, false: lights whose query found no pixel are still shaded (the stencil
  // only limits them).
  bool conditional_rendering = true;
  // The sun's stencil pre-pass: only pixels whose G-buffer sun occlusion is above zero are
  // shaded by the sun. false: every pixel with geometry is.
  bool sun_stencil = true;
  // Shadow filtering defaults (docs/RENDERING.md): depth bias in D16 units and slope factor,
  // normal offset in shadow-map texels.
  float shadow_bias_constant = 2.0f;
  float shadow_bias_slope = 2.5f;
  float shadow_normal_offset_texels = 1.5f;
  // PCF taps per local-light shadow lookup, each a hardware 2x2 bilinear compare, in a square
  // kernel one texel apart: 1, 4, 9 (3x3, the default) or 16; other counts take the nearest
  // square (shadow_kernel_width). The reference mode always takes 16. The sun's cascades keep
  // their 3x3 kernel.
  uint32_t shadow_filter_taps = 9;
  // The local lights' shadow map, texels per side ("Max 1024x1024xD16 shadow map" in the talk):
  // a spot fills it, a point light's six faces take a 3x2 grid of size / 3 tiles. Rounded to a
  // power of two in [256, 4096] (shadow_map_size_of). The reference mode takes at least
  // kReferenceShadowMapSize. The sun's cascade map stays 1024 (2x2 tiles of kCascadeSize).
  uint32_t shadow_map_size = 1024;
  // Local shadow maps kept between frames (ShadowMaps, kShadowCacheSlots of them): a light whose
  // map would come out the same (its projection, its casters and their places, the map's size
  // and bias, the scene) is copied from the kept map instead of rendered again;
  // FrameStats::shadow_maps_reused counts them. Lists with skinned casters are always rendered.
  bool shadow_cache = true;
  // Post-processing's quality knobs (the look is FrameDescription::post; docs/BENCHMARKS.md
  // "Post-processing against references"): the motion blur's gather taps along a pixel's
  // neighbourhood motion (1..64), the depth of field's golden-angle taps (1..128), and whether
  // a blurred near field spreads over the in-focus pixels around it (a second gather bounded by
  // the near CoC's dilated tile maximum). Out of range: render() throws naming the setting.
  uint32_t motion_blur_samples = 12;
  uint32_t dof_taps = 24;
  bool dof_near_field = true;
  // The particles' target (the talk: "lower resolution rendering available for fill-rate
  // intensive effects, half and quarter screen size"): 1 draws them into RT0 at full size; 2 or
  // 4 into a target of 1/2 or 1/4 the width and height, depth tested against the depth's
  // farthest value per block in their shader, then composited over RT0 by a nearest-depth
  // upsample (docs/RENDERING.md "Particles"). Other values: render() throws naming the setting.
  uint32_t particle_resolution = 1;
  // The forward transparent pass: the talk's has no shadows (false); true shadows the
  // transparents with the first sun's cascades (docs/BENCHMARKS.md "Transparents": its cost).
  bool transparent_sun_shadow = false;
  // Dynamic objects' image-based lighting (FrameDescription::ibl_maps): true the talk's 8x8 map
  // per object, read from the IBL atlas; false its nine SH coefficients evaluated per pixel
  // (docs/BENCHMARKS.md "Pre-baked light": the two compared).
  bool ibl_map = true;
  GBufferView view = GBufferView::final_image;
  // MSAA (RendererDesc::samples above 1): what makes a pixel an edge, shaded per sample rather
  // than once (docs/RENDERING.md "MSAA"): a sample's view depth differs from sample 0's by more
  // than msaa_edge_depth of it, its normal by more than the angle whose cosine is
  // msaa_edge_normal, or its albedo, sun occlusion, specular power or intensity by more than
  // msaa_edge_material; and always background against geometry, weapon against world.
  float msaa_edge_depth = 0.02f;
  float msaa_edge_normal = 0.95f;
  float msaa_edge_material = 0.05f;
  // MSAA: an edge pixel's samples split the shadow kernel's taps between them, each taking every
  // samples-th (the talk: "alternate taps between both samples: half quality on edges, full
  // quality elsewhere"), so the pixel's samples together take the kernel once; false: each
  // sample takes the whole kernel (local lights' PCF and the sun's cascades).
  bool msaa_shadow_taps_alternate = true;
  MsaaLighting msaa_lighting = MsaaLighting::edges;
  // MSAA: the final image resolved after the tone map (each of RT0's samples through the output's
  // clamp or the post pass's tone curve, then their mean: a bright edge keeps its coverage);
  // false: the tone map of the linear mean (the resolve every post effect reads), where an edge
  // between light brighter than white and dark saturates to white.
  bool msaa_resolve_after_tone_map = true;
};

// The G-buffer's precision. `talk`: the talk's packing (gbuffer_encoding.h: 4x RGBA8-class
// targets + D24S8). `reference`: nothing packed for speed, the measure every optimisation's
// image error is taken against (docs/RENDERING.md "Reference mode"): RGBA16F accumulation
// without the [0..2] clamp, octahedral RG32F normals, D32 depth with reversed Z. The same
// FrameDescription renders in either.
enum class GBufferPrecision : uint8_t { talk, reference };

// The kernel width (1..4) for a tap count: the nearest square.
uint32_t shadow_kernel_width(uint32_t taps);
// The shadow map side RendererSettings::shadow_map_size asks for: the nearest power of two in
// [256, 4096].
uint32_t shadow_map_size_of(uint32_t requested);
constexpr uint32_t kReferenceShadowMapSize = 2048;

// Frames the CPU may run ahead of the device (RendererDesc::frames_in_flight is 1..this).
constexpr uint32_t kMaxFramesInFlight = 3;

struct RendererDesc {
  uint32_t width = 1280;
  uint32_t height = 720;
  // Format of images passed to render_to(); the offscreen output always uses R8G8B8A8_SRGB.
  VkFormat external_format = VK_FORMAT_UNDEFINED;
  GBufferPrecision precision = GBufferPrecision::talk;
  // Frames recorded and submitted before the first of them must have finished: while the
  // device renders frame N, the CPU simulates, extracts and records frame N + 1 (submit()). Each
  // has its own command buffer, fence, host-written buffers, descriptor sets and query pools.
  // 1 waits for every frame before the next is prepared.
  uint32_t frames_in_flight = 2;
  // MSAA (docs/RENDERING.md "MSAA"): samples per pixel of the G-buffer, its depth-stencil and
  // every pass drawing into them; a count the device offers (DeviceInfo::sample_counts:
  // lavapipe 1 and 4). Above 1 the frame resolves the G-buffer and the light accumulation into
  // 1x images, which post-processing, the output and every readback read.
  uint32_t samples = 1;
};

// MSAA's default from measurement (the sandbox's `--msaa auto`, docs/RENDERING.md "MSAA"): the
// frame times a device took at the sample counts measured, ascending from 1, each its median;
// the largest count whose frame fits `budget_ms`, and one sample when even one sample's frame
// does not (a device that cannot hold the frame rate at one sample has nothing to spend on
// more). A count measured past the budget ends the choice: the counts above it are not taken.
struct SampleCountTime {
  uint32_t samples = 1;
  double frame_ms = 0.0;
};
uint32_t pick_sample_count(const std::vector<SampleCountTime>& measured, double budget_ms);

// The image render_to() writes into, with the layouts it arrives in and must leave in.
struct ExternalTarget {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkImageLayout final_layout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkSemaphore wait = VK_NULL_HANDLE;    // signalled when the image may be written
  VkSemaphore signal = VK_NULL_HANDLE;  // signalled when rendering finished
  // The image's size, 0 for the renderer's. Larger than the renderer (dynamic resolution): the
  // frame renders at the renderer's size and is blitted, filtered, onto the image before the
  // overlay draws at the image's size; the image then needs transfer-destination usage.
  uint32_t width = 0, height = 0;
  bool transfer_dst = false;
  // Recorded after the output pass into the frame's command buffer, with the image in
  // COLOR_ATTACHMENT_OPTIMAL (and left so): the debug overlay draws here.
  std::function<void(VkCommandBuffer)> overlay;
};

// What a submitted frame copies out for the caller as its last pass (the capture helper: a
// readback waits only for the frame it reads, and the frames after it keep running).
struct Capture {
  bool output = false;  // the final image (offscreen frames: submit(), not submit_to())
  std::array<bool, 4> gbuffer{};  // raw G-buffer targets, as read_gbuffer() gives them
  bool depth = false;             // as read_depth() gives it
  bool any() const { return output || depth || gbuffer[0] || gbuffer[1] || gbuffer[2] || gbuffer[3]; }
};

// A frame on its way through the device (DeferredRenderer::submit); finish() redeems it.
struct FrameTicket {
  uint64_t serial = 0;  // frames count from 1 per renderer; 0 is no frame
};

// A finished frame: its statistics, GPU times and query results included, and what it captured.
struct FrameResult {
  uint64_t serial = 0;
  FrameStats stats;
  HostImage output;                   // Capture::output
  std::array<HostImage, 4> gbuffer;   // Capture::gbuffer
  std::vector<float> depth;           // Capture::depth
};

class DeferredRenderer {
 public:
  DeferredRenderer(const Context& ctx, const PipelineCache& cache, const RendererDesc& desc);
  ~DeferredRenderer();
  DeferredRenderer(const DeferredRenderer&) = delete;
  DeferredRenderer& operator=(const DeferredRenderer&) = delete;

  // `lightmaps`: the level's baked lightmaps, uploaded with it in `format` (DrawPart::lightmap
  // indexes their parts); null: none.
  std::unique_ptr<GpuScene> upload(const SceneAsset& asset, const LightmapSet* lightmaps = nullptr,
                                   LightmapFormat format = LightmapFormat::yuv_bc3) const;

  // Frames in flight. submit() prepares, records and submits a frame into the offscreen output
  // and returns without waiting for the device: only when every slot is busy (frames_in_flight
  // frames submitted and not finished) does it first wait for the oldest. Neither `frame` nor
  // anything it points to is read after it returns; `scene` must stay alive until the frames
  // that draw it have finished (retire() keeps one alive for as long as that).
  FrameTicket submit(const FrameDescription& frame, const GpuScene& scene, const Capture& capture = {});
  // The same into `target` (the renderer's size, or larger: ExternalTarget::width): a swapchain
  // image (Window::draw).
  FrameTicket submit_to(const FrameDescription& frame, const GpuScene& scene, const ExternalTarget& target);
  // Waits for that frame (only that one) and returns its result. Each ticket is redeemed once;
  // results of frames not yet redeemed are kept for the last kMaxUnclaimedResults frames.
  // Throws render::Error for a ticket never issued, already redeemed or dropped.
  FrameResult finish(FrameTicket ticket);
  static constexpr std::size_t kMaxUnclaimedResults = 8;
  // Waits until the device has finished every submitted frame.
  void wait_idle();
  // Keeps `object` (a GpuScene being replaced, say) alive until every frame submitted so far
  // has finished, then destroys it.
  void retire(std::shared_ptr<const void> object);
  uint32_t frames_in_flight() const;

  // Renders into the offscreen output and waits for it: finish(submit(frame, scene)).stats.
  FrameStats render(const FrameDescription& frame, const GpuScene& scene);
  // Renders into `target` (same size as the renderer) and waits for it.
  FrameStats render_to(const FrameDescription& frame, const GpuScene& scene, const ExternalTarget& target);

  // The readbacks below wait for every submitted frame, then copy what the last one left (for a
  // frame among others in flight, ask submit() for a Capture instead).
  // The last offscreen frame, as sRGB-encoded RGBA8.
  HostImage read_output() const;
  // The readbacks below need a frame rendered at the current size (after resize(), render first).
  // One G-buffer render target of the last frame (0..3 = RT0..RT3), raw texels as stored:
  // RGBA8 targets as u8 RGBA (sRGB targets still encoded), RT1 as f16 with 2 channels; with the
  // reference precision RT0 as f16 RGBA and RT1 as f32 with 2 channels.
  HostImage read_gbuffer(uint32_t target);
  // The last frame's depth buffer as stored, floats in [0, 1], row-major, top row first: the weapon
  // in [0, kWeaponDepthEnd), the world after (encoding::world_depth_from_stored maps it back).
  // The reference precision stores reversed Z: the background 0, the world in [0, 1 -
  // kWeaponDepthEnd], the weapon above (encoding::*_reference map it back).
  std::vector<float> read_depth();
  // The sun's cascade map of the last frame: kShadowSize^2 D16 texels, row-major; cascade c is
  // the kCascadeSize tile at (c % 2, c / 2).
  std::vector<uint16_t> read_cascade_map();

  RendererSettings& settings() { return settings_; }

  // Adds a pass module to every following frame, after the built-in passes and before the
  // output pass (render_pass.h: one new file and this line).
  void add_pass(std::unique_ptr<PassModule> pass);
  // The last frame's graph as Graphviz text: passes, resources, reads and writes, what was culled
  // and why (halogen_sandbox --dump-graph).
  std::string frame_graph_dot() const;

  // The decal kinds frames may name (Decal::material indexes set.kinds), uploaded as array
  // textures. Replaces the previous set; until the first, a frame with decals is refused.
  // Throws render::Error for an empty set or images that do not match set.size.
  void set_decals(const DecalSet& set);

  // Recreates size-dependent targets (window resize). Waits for the device.
  void resize(uint32_t width, uint32_t height);

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  // Bytes of the G-buffer (4 colour targets + depth-stencil) at the current size.
  std::size_t gbuffer_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RendererSettings settings_;
  uint32_t width_ = 0;
  uint32_t height_ = 0;
};

}  // namespace halogen::render
