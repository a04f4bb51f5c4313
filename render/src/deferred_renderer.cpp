// See deferred_renderer.h. The renderer owns the shared frame resources (passes/core.h) and the
// pass modules (passes/*.h); each frame it prepares the CPU data, adds every module's pass to the
// frame graph in the talk's order (build_graph: the frame on one screen), lets the graph cull and
// synchronise them, records and submits; up to frames_in_flight frames run on the device while
// the CPU prepares the next, each in its own slot (command buffer, fence, buffers, sets,
// queries), and a frame's timestamps, queries and captures are read once its fence signals.
#include "halogen/render/deferred_renderer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>

#include "halogen/render/context.h"
#include "halogen/render/frame_graph.h"
#include "halogen/render/log.h"
#include "halogen/render/pipeline_cache.h"
#include "halogen/render/vk_check.h"
#include "passes/capture_pass.h"
#include "passes/core.h"
#include "passes/decal_pass.h"
#include "passes/geometry_pass.h"
#include "passes/light_list.h"
#include "passes/light_methods.h"
#include "passes/lighting_pass.h"
#include "passes/msaa_pass.h"
#include "passes/post_pass.h"
#include "passes/prebaked_light.h"
#include "passes/shadow_maps.h"
#include "passes/sun.h"
#include "passes/particle_pass.h"
#include "passes/transparent_pass.h"
#include "passes/upscale_pass.h"

namespace halogen::render {
namespace {

constexpr uint32_t kMaxPasses = 48;  // timestamp pairs per frame

// The overlay (render_to()'s callback: the debug UI) draws into the display image after the output.
class OverlayPass : public PassModule {
 public:
  explicit OverlayPass(Core& core) : core_(core) {}
  const char* name() const override { return "overlay"; }
  void add(PassContext& pc) override {
    const FrameState& f = core_.frame;
    const bool any = f.overlay && *f.overlay;
    pc.graph.add_pass(
        name(),
        [&](PassBuilder& b) {
          b.use(f.present, use::color_blend);
          b.side_effects();
          b.has_work(any, "no overlay");
        },
        [this](VkCommandBuffer cmd) { (*core_.frame.overlay)(cmd); });
  }

 private:
  Core& core_;
};

}  // namespace

const char* lighting_method_name(LightingMethod method) {
  static constexpr const char* kNames[] = {"stencil_volumes", "full_screen", "tiled", "forward_single_pass",
                                           "forward_multi_pass", "adaptive"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(LightingMethod::count));
  const auto i = static_cast<std::size_t>(method);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

const char* msaa_lighting_name(MsaaLighting scheme) {
  static constexpr const char* kNames[] = {"edges", "talk", "every_sample"};
  static_assert(std::size(kNames) == static_cast<std::size_t>(MsaaLighting::count));
  const auto i = static_cast<std::size_t>(scheme);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

// output.frag switches on the same numbers (shared/bindings.h).
static_assert(uint32_t(GBufferView::final_image) == HALOGEN_VIEW_FINAL && uint32_t(GBufferView::albedo) == HALOGEN_VIEW_ALBEDO &&
              uint32_t(GBufferView::normals) == HALOGEN_VIEW_NORMALS &&
              uint32_t(GBufferView::spec_power) == HALOGEN_VIEW_SPEC_POWER &&
              uint32_t(GBufferView::spec_intensity) == HALOGEN_VIEW_SPEC_INTENSITY &&
              uint32_t(GBufferView::motion) == HALOGEN_VIEW_MOTION && uint32_t(GBufferView::depth) == HALOGEN_VIEW_DEPTH &&
              uint32_t(GBufferView::sun_occlusion) == HALOGEN_VIEW_SUN_OCCLUSION &&
              uint32_t(GBufferView::intensity) == HALOGEN_VIEW_INTENSITY &&
              uint32_t(GBufferView::cascades) == HALOGEN_VIEW_CASCADES && uint32_t(GBufferView::count) == HALOGEN_VIEW_COUNT);

const char* gbuffer_view_name(GBufferView view) {
  static constexpr const char* names[] = {"final",  "albedo", "normals",       "spec_power", "spec_intensity",
                                          "motion", "depth",  "sun_occlusion", "intensity",  "cascades"};
  const auto i = static_cast<uint32_t>(view);
  return i < static_cast<uint32_t>(GBufferView::count) ? names[i] : "unknown";
}

uint32_t pick_sample_count(const std::vector<SampleCountTime>& measured, double budget_ms) {
  uint32_t chosen = 1;
  for (const SampleCountTime& m : measured) {
    if (!(m.frame_ms <= budget_ms)) break;  // NaN too
    chosen = std::max(chosen, m.samples);
  }
  return chosen;
}

uint32_t shadow_map_size_of(uint32_t requested) {
  uint32_t size = 256;
  while (size < 4096 && size * 3 < requested * 2) size *= 2;  // past 1.5x the size: the next one
  return size;
}

uint32_t shadow_kernel_width(uint32_t taps) {
  return std::clamp(static_cast<uint32_t>(std::lround(std::sqrt(double(taps)))), 1u, 4u);
}

struct DeferredRenderer::Impl {
  Core core;
  PrebakedLight prebaked{core};
  GeometryPass geometry{core, prebaked};
  WeaponPass weapon{core, geometry};
  DecalPass decals{core};
  ShadowMaps shadows{core};
  Sun sun{core, shadows};
  LightList light_list;
  VolumeMeshes volumes{core};
  ForwardLists forward_lists{core};
  StencilVolumes stencil_volumes{core, light_list, shadows, volumes};
  FullScreenLights full_screen{core, shadows, volumes};
  TiledLights tiled{core};
  ForwardSinglePass forward_single{core, geometry, forward_lists};
  ForwardMultiPass forward_multi{core, geometry, forward_lists};
  AdaptiveLighting adaptive{stencil_volumes, tiled};
  LightingPass lighting{core, sun};
  TransparentPass transparent{core, geometry};
  ParticlePass particles{core};
  GBufferResolvePass gbuffer_resolve{core};            // multisampled only
  EdgePass msaa_edges{core};                           // multisampled only
  AccumulationResolvePass accumulation_resolve{core};  // multisampled only
  PostPass post{core};
  OutputPass output{core};
  CapturePass capture{core};
  OverlayPass overlay{core};
  UpscalePass upscale{core};
  std::vector<std::unique_ptr<PassModule>> extra_passes;  // DeferredRenderer::add_pass, before the output

  FrameGraph graph;
  // One per frame in flight: its commands, its fence, its timestamps and what it has become.
  struct InFlight {
    OwnedCommandPool command_pool;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    OwnedFence fence;
    OwnedQueryPool timestamps;
    uint64_t serial = 0;   // the frame last submitted from this slot
    bool pending = false;  // submitted, its results not collected yet
    FrameStats stats;      // the CPU's part at submit; the device's added by collect()
    std::chrono::steady_clock::time_point start;
  };
  PerFrame<InFlight> in_flight{core.slot};
  uint64_t next_serial = 1;
  std::deque<FrameResult> unclaimed;  // collected before finish() asked (oldest first)
  // retire(): objects kept until the frame with this serial has finished.
  std::vector<std::pair<uint64_t, std::shared_ptr<const void>>> retired;
  FrameDescription reversed_frame;  // reversed Z: the frame with its projections flipped (capacity kept)

  Impl(const Context& ctx, const PipelineCache& cache, const RendererDesc& desc) : core(ctx, cache, desc) {
    core.for_each_slot([&] {
      InFlight& fl = *in_flight;
      VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
      cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
      cp.queueFamilyIndex = ctx.queue_family();
      VkCommandPool pool;
      HALOGEN_VK(vkCreateCommandPool(ctx.device(), &cp, nullptr, &pool));
      fl.command_pool = OwnedCommandPool(ctx.device(), pool);
      VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      ca.commandPool = fl.command_pool;
      ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      ca.commandBufferCount = 1;
      HALOGEN_VK(vkAllocateCommandBuffers(ctx.device(), &ca, &fl.cmd));
      VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      VkFence f;
      HALOGEN_VK(vkCreateFence(ctx.device(), &fi, nullptr, &f));
      fl.fence = OwnedFence(ctx.device(), f);
      if (ctx.info().timestamps) fl.timestamps = core.make_query_pool(VK_QUERY_TYPE_TIMESTAMP, 2 * kMaxPasses);
    });
  }

  LocalLighting& method(LightingMethod m) {
    switch (m) {
      case LightingMethod::full_screen: return full_screen;
      case LightingMethod::tiled: return tiled;
      case LightingMethod::forward_single_pass: return forward_single;
      case LightingMethod::forward_multi_pass: return forward_multi;
      case LightingMethod::adaptive: return adaptive;
      default: return stencil_volumes;
    }
  }

  // The size-dependent targets, named in every slot's sets (the caller waited for the device).
  void create_targets(uint32_t w, uint32_t h) {
    core.create_targets(w, h);
    core.for_each_slot([&] {
      core.write_target_descriptors();
      decals.write_target_descriptors();
      tiled.write_target_descriptors();
    });
    output.write_target_descriptors();
    accumulation_resolve.write_target_descriptors();
    post.create_targets(w, h);
    particles.drop_targets();
  }

  // The frame, in the talk's order. Every module adds its pass; the graph culls those without
  // work (the stats say why) and derives the barriers between them.
  void build_graph(PassContext& pc) {
    prebaked.add(pc);             // the objects' IBL maps into this frame's atlas
    geometry.add(pc);             // fill the G-buffer; RT0 starts with the pre-baked light
    weapon.add(pc);               // the view-model in the first 5% of the depth range
    forward_multi.pass().add(pc); // forward multi-pass: objects again per light
    decals.add(pc);               // a subset of the G-buffer under box volumes
    if (core.multisampled()) {
      gbuffer_resolve.add(pc);  // RT1-3 and depth, sample 0, into 1x images
      msaa_edges.add(pc);       // the stencil's edge bit where a pixel's samples differ
    }
    stencil_volumes.query_pass().add(pc);  // determine lit pixels: stencil marks, occlusion queries
    sun.add_passes(pc);           // the sun's reach, then its cascaded shadow maps
    lighting.add(pc);             // shade lit pixels: sky, sun, local lights (with their shadow maps)
    tiled.pass().add(pc);         // tiled: the compute alternative
    transparent.add(pc);          // alpha-blended parts, back to front, forward-lit
    particles.add(pc);            // particles, lit per vertex by extraction, at full or low resolution
    for (auto& pass : extra_passes) pass->add(pc);
    if (core.multisampled()) accumulation_resolve.add(pc);  // RT0's samples averaged into its 1x image
    post.add(pc);                 // post-processing: bloom, tone curve, colour correction, grain
    output.add(pc);               // RT0 to the display image (when post-processing is off)
    upscale.add(pc);              // dynamic resolution: the display onto the larger window image
    overlay.add(pc);              // the debug UI, windowed, at the window's size
    capture.add(pc);              // readbacks the caller asked for
  }

  // The G-buffer, depth, cascade map and predicates as graph resources, with the states they
  // start the frame in and must end it in.
  void import_resources(PassContext& pc, VkImage display) {
    FrameState& f = core.frame;
    const ResourceUse discard{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE};
    static const char* kTargetNames[kGBufferTargets] = {"RT0 accumulation", "RT1 normals", "RT2 motion, specular",
                                                        "RT3 albedo, sun occlusion"};
    static const char* kResolvedNames[kGBufferTargets] = {"RT0 resolved", "RT1 resolved", "RT2 resolved",
                                                          "RT3 resolved"};
    // Multisampled, the targets live within the frame and their 1x resolves are kept instead.
    const bool ms = core.multisampled();
    for (uint32_t i = 0; i < kGBufferTargets; ++i) {
      f.gbuffer[i] = graph.import_image(kTargetNames[i], core.gbuffer[i].handle(), VK_IMAGE_ASPECT_COLOR_BIT, discard);
      f.resolved[i] = ms ? graph.import_image(kResolvedNames[i], core.resolved(i).handle(), VK_IMAGE_ASPECT_COLOR_BIT, discard)
                         : f.gbuffer[i];
      graph.keep(f.resolved[i], use::sampled);  // read_gbuffer() after the frame
      pc.gbuffer[i] = f.gbuffer[i];
      pc.gbuffer_views[i] = core.gbuffer[i].view();
    }
    pc.gbuffer_formats = {core.accumulation_format, core.normal_format, kMotionSpecFormat, kAlbedoFormat};
    pc.samples = core.samples;
    f.depth = pc.depth = graph.import_image("depth-stencil", core.depth.handle(), core.depth.aspect(), discard);
    f.resolved_depth = ms ? graph.import_image("depth resolved", core.resolved_depth().handle(),
                                               core.resolved_depth().aspect(), discard)
                          : f.depth;
    graph.keep(f.resolved_depth, use::depth_sampled);  // read_depth()
    f.cascade_map = graph.import_image("sun cascades", sun.cascade_map().handle(), VK_IMAGE_ASPECT_DEPTH_BIT, use::sampled);
    graph.keep(f.cascade_map, use::sampled);  // the lighting set names it in every frame
    const ResourceUse idle{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE};
    f.predicates = graph.import_buffer("light predicates", stencil_volumes.predicates(), idle);
    f.sun_predicate = graph.import_buffer("sun predicate", sun.predicate(), idle);
    // The display image arrives after the swapchain's semaphore, or after the previous frame's
    // copies out of it (the offscreen output: any stage of the frames before), contents unneeded.
    const ResourceUse arrive{VK_IMAGE_LAYOUT_UNDEFINED,
                             f.offscreen ? VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT : VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                             VK_ACCESS_2_NONE};
    f.display = pc.display = graph.import_image("display", display, VK_IMAGE_ASPECT_COLOR_BIT, arrive);
  }

  // Everything recording indexes is checked here, before a command is recorded.
  void validate(const FrameDescription& frame, const GpuScene& scene) const;

  // Reversed Z applied to the frame's projections; every matrix and inverse built from them
  // follows. (The copy is the reference mode's only per-frame extra on the CPU.)
  const FrameDescription& with_depth_convention(const FrameDescription& frame) {
    if (!core.reversed_z) return frame;
    reversed_frame = frame;
    View& v = reversed_frame.view;
    v.proj = reversed_z_projection(v.proj);
    v.weapon_proj = reversed_z_projection(v.weapon_proj);
    v.prev_view_proj = reversed_z_projection(v.prev_view_proj);
    v.prev_weapon_view_proj = reversed_z_projection(v.prev_weapon_view_proj);
    return reversed_frame;
  }

  // The CPU side of the frame: buffers, the light list, the method's data.
  void prepare(const FrameDescription& frame, const GpuScene& scene, const RendererSettings& settings, uint32_t w,
               uint32_t h, FrameStats& stats) {
    FrameState& f = core.frame;
    f.desc = &frame;
    f.scene = &scene;
    f.settings = &settings;
    f.stats = &stats;
    f.w = w;
    f.h = h;
    f.method = &method(settings.lighting);
    f.has_geometry = !frame.opaque.empty();
    f.light_count = f.has_geometry ? static_cast<uint32_t>(frame.lights.size()) : 0;
    core.write_frame_data(frame, w, h, settings);
    core.write_skinned_vertices(frame);
    decals.write_decals(frame);
    f.method->ensure_pipelines();
    shadows.ensure_size(settings);
    light_list.prepare(core, f.method->shadow_maps(), f.method->weapon_lights());
    route_lights(settings);
    stats.lights_unshadowed = light_list.unshadowed;
    stats.lights_tiled = static_cast<uint32_t>(f.tiled_lights.size());
    stats.lights_non_finite = light_list.non_finite;
    stencil_volumes.prepare();  // its query pool and predicates are graph resources every frame
    if (f.method != &stencil_volumes) f.method->prepare();
    shadows.write(frame, settings);
    sun.write(frame, settings);
    transparent.write_lights();
    particles.prepare(frame, settings);
    prebaked.prepare(frame, scene, settings);
  }

  // Which lights go to the stencil volumes and which to the tiled pass (FrameState). The
  // adaptive split: above the settings' count the unshadowed lights are shaded in the tiled
  // pass, in every pixel's depth range, and not again over the weapon (the tiled pass shades the
  // weapon's pixels with the rest).
  void route_lights(const RendererSettings& settings) {
    FrameState& f = core.frame;
    f.volume_lights.clear();
    f.tiled_lights.clear();
    const LightingMethod m = f.method->kind();
    // Multisampled, the tiled pass stores to RT0 as a multisampled storage image; on a device
    // without those, it does not exist and the adaptive method gives every light to the volumes.
    const bool tiled_built = !core.multisampled() || core.tiled_msaa();
    if (m == LightingMethod::tiled && !tiled_built)
      throw Error("renderer: the tiled lighting method at " + std::to_string(core.samples) +
                  " samples (RendererDesc::samples) needs shaderStorageImageMultisample, which device '" +
                  core.ctx.info().name + "' lacks; use stencil_volumes or adaptive");
    const bool split = m == LightingMethod::adaptive && f.light_count > settings.adaptive_tiled_above && tiled_built;
    for (uint32_t i = 0; i < f.light_count; ++i) {
      if (m == LightingMethod::tiled || (split && f.lights[i].shadow < 0)) {
        f.tiled_lights.push_back(i);
        f.lights[i].push.params.w = 2.0f;  // every pixel's depth range (LightList)
        light_list.weapon_index[i] = -1;
      } else if (m == LightingMethod::stencil_volumes || m == LightingMethod::adaptive) {
        f.volume_lights.push_back(i);
      }
    }
  }

  // A frame target: the offscreen output or the caller's image; with a `present` image (larger
  // than the render: dynamic resolution) `image` is the upscale pass's display, blitted onto it.
  struct Target {
    VkImage image;
    VkImageView view;
    VkImageLayout final_layout;
    bool offscreen;
    VkSemaphore wait, signal;
    const std::function<void(VkCommandBuffer)>* overlay;
    VkImage present = VK_NULL_HANDLE;
    uint32_t present_w = 0, present_h = 0;
  };

  FrameTicket submit(const FrameDescription& input, const GpuScene& scene, uint32_t w, uint32_t h, const Target& t,
                     const RendererSettings& settings, const Capture& wanted) {
    validate(input, scene);
    core.slot = static_cast<uint32_t>((next_serial - 1) % core.frames_in_flight);
    InFlight& fl = *in_flight;
    if (fl.pending) keep_unclaimed(collect());  // the slot's previous frame
    const FrameDescription& frame = with_depth_convention(input);
    fl.stats = FrameStats{};
    fl.stats.msaa_samples = core.samples;
    if (core.multisampled()) fl.stats.msaa_lighting = msaa_lighting_name(settings.msaa_lighting);
    fl.start = std::chrono::steady_clock::now();
    prepare(frame, scene, settings, w, h, fl.stats);
    FrameState& f = core.frame;
    f.display_view = t.view;
    f.offscreen = t.offscreen;
    f.overlay = t.overlay;
    post.prepare(frame, settings);
    capture.request(wanted);

    graph.reset();
    PassContext pc{core.ctx, core.cache, frame, settings, fl.stats, graph, w, h};
    pc.frame_slot = core.slot;
    pc.frames_in_flight = core.frames_in_flight;
    import_resources(pc, t.image);
    f.present = f.display;
    f.present_image = t.present;
    f.present_w = t.present_w;
    f.present_h = t.present_h;
    if (t.present) {  // the window's image arrives after its semaphore; the blit is its first use
      const ResourceUse arrive{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE};
      f.present = graph.import_image("window image", t.present, VK_IMAGE_ASPECT_COLOR_BIT, arrive);
    }
    graph.keep(f.present, t.offscreen ? use::transfer_read
                                      : ResourceUse{t.final_layout, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                                                    VK_ACCESS_2_MEMORY_READ_BIT});
    build_graph(pc);
    graph.compile();
    if (graph.passes().size() > kMaxPasses)
      throw Error("frame graph: more than " + std::to_string(kMaxPasses) + " passes");
    record(fl);
    note_passes(fl.stats);
    fl.stats.cpu_record_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fl.start).count();

    VkPipelineStageFlags wait_stage =
        t.present ? VK_PIPELINE_STAGE_TRANSFER_BIT : VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo info{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    info.commandBufferCount = 1;
    info.pCommandBuffers = &fl.cmd;
    info.waitSemaphoreCount = t.wait ? 1 : 0;
    info.pWaitSemaphores = &t.wait;
    info.pWaitDstStageMask = &wait_stage;
    info.signalSemaphoreCount = t.signal ? 1 : 0;
    info.pSignalSemaphores = &t.signal;
    VkFence fence = fl.fence;
    HALOGEN_VK(vkResetFences(core.ctx.device(), 1, &fence));
    HALOGEN_VK(vkQueueSubmit(core.ctx.queue(), 1, &info, fence));
    f.desc = nullptr;  // the caller's frame is not read after this
    fl.serial = next_serial++;
    fl.pending = true;
    return FrameTicket{fl.serial};
  }

  void record(InFlight& fl) {
    const VkCommandBuffer cmd = fl.cmd;
    HALOGEN_VK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    HALOGEN_VK(vkBeginCommandBuffer(cmd, &begin));
    const VkQueryPool timestamps = fl.timestamps;
    if (timestamps) vkCmdResetQueryPool(cmd, timestamps, 0, 2 * kMaxPasses);
    stencil_volumes.reset_queries(cmd);
    sun.reset_queries(cmd);
    auto stamp = [&](uint32_t query) {
      if (timestamps) vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps, query);
    };
    graph.execute(cmd, [&](PassId p) { stamp(2 * p); }, [&](PassId p) { stamp(2 * p + 1); });
    HALOGEN_VK(vkEndCommandBuffer(cmd));
  }

  // At submit: what ran and what was culled, and what the frame asked of its lights.
  void note_passes(FrameStats& stats) const {
    for (const GraphPass& pass : graph.passes()) {
      PassStats ps;
      ps.name = pass.name;
      ps.recorded = !pass.culled;
      ps.culled = pass.cull_reason;
      stats.passes.push_back(ps);
    }
    stats.lights_submitted = static_cast<uint32_t>(core.frame.desc->lights.size());
    if (stats.lights.empty()) {  // not queried: nothing known per light, but whether it was tiled
      stats.lights.resize(stats.lights_submitted);
      if (stats.lights_tiled == stats.lights_submitted)
        for (LightStats& l : stats.lights) l.tiled = true;
    }
  }

  // Waits for the current slot's frame and adds what the device measured: the passes' GPU
  // times, the sun's and the lights' queries, the captures.
  FrameResult collect() {
    InFlight& fl = *in_flight;
    VkFence fence = fl.fence;
    HALOGEN_VK(vkWaitForFences(core.ctx.device(), 1, &fence, VK_TRUE, UINT64_MAX));
    fl.pending = false;
    FrameResult result;
    result.serial = fl.serial;
    result.stats = std::move(fl.stats);
    FrameStats& stats = result.stats;
    stats.frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fl.start).count();
    // Every pass's timestamps, asked without waiting (the fence has signalled): those the
    // device wrote are available, a culled pass's never are.
    for (uint32_t p = 0; p < stats.passes.size() && fl.timestamps; ++p) {
      uint64_t ticks[4]{};  // value, availability; twice
      const VkResult r = vkGetQueryPoolResults(core.ctx.device(), fl.timestamps, 2 * p, 2, sizeof ticks, ticks,
                                               2 * sizeof(uint64_t),
                                               VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
      if ((r != VK_SUCCESS && r != VK_NOT_READY) || !ticks[1] || !ticks[3]) continue;
      stats.passes[p].timed = true;
      stats.passes[p].gpu_ms = double(ticks[2] - ticks[0]) * core.ctx.info().timestamp_period_ns * 1e-6;
    }
    sun.read_results(stats);
    stencil_volumes.read_results(stats);
    tiled.read_results(stats);
    msaa_edges.read_results(stats);
    capture.read(result);
    std::erase_if(retired, [&](const auto& r) { return r.first <= fl.serial; });
    return result;
  }

  void keep_unclaimed(FrameResult result) {
    unclaimed.push_back(std::move(result));
    if (unclaimed.size() > kMaxUnclaimedResults) unclaimed.pop_front();
  }

  FrameResult finish(FrameTicket ticket) {
    for (auto it = unclaimed.begin(); it != unclaimed.end(); ++it) {
      if (it->serial != ticket.serial) continue;
      FrameResult result = std::move(*it);
      unclaimed.erase(it);
      return result;
    }
    for (uint32_t s = 0; s < core.frames_in_flight; ++s) {
      if (!in_flight[s].pending || in_flight[s].serial != ticket.serial) continue;
      core.slot = s;
      return collect();
    }
    throw Error("finish: frame " + std::to_string(ticket.serial) +
                (ticket.serial == 0 || ticket.serial >= next_serial ? " was never submitted"
                                                                     : " was already finished (or its result dropped)"));
  }

  void wait_idle() {
    for (uint32_t s = 0; s < core.frames_in_flight; ++s) {
      if (!in_flight[s].pending) continue;
      core.slot = s;
      keep_unclaimed(collect());
    }
    std::sort(unclaimed.begin(), unclaimed.end(), [](const FrameResult& a, const FrameResult& b) { return a.serial < b.serial; });
    retired.clear();
  }

  // Copies `image` (in `layout`, left so) into a host buffer of `bytes`, after every frame.
  Buffer read_image(VkImage image, VkImageAspectFlags aspect, VkImageLayout layout, uint32_t w, uint32_t h,
                    VkDeviceSize bytes) {
    wait_idle();
    Buffer readback(core.ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    core.ctx.submit_and_wait([&](VkCommandBuffer c) {
      const bool move = layout != VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      if (move)
        image_barrier(c, image, aspect, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      VkBufferImageCopy copy{};
      copy.imageSubresource = {aspect == (VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT) ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT) : aspect, 0, 0, 1};
      copy.imageExtent = {w, h, 1};
      vkCmdCopyImageToBuffer(c, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle(), 1, &copy);
      if (move)
        image_barrier(c, image, aspect, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
    });
    return readback;
  }
};

void DeferredRenderer::Impl::validate(const FrameDescription& frame, const GpuScene& scene) const {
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
  if (frame.ibl_sh.size() != frame.ibl_maps.size())
    throw Error("frame description: " + std::to_string(frame.ibl_sh.size()) + " IBL coefficient sets for " +
                std::to_string(frame.ibl_maps.size()) + " IBL maps (one each)");
  auto check_ibl = [&](const DrawPart& part, const char* list) {
    if (part.ibl != kNoIbl && (part.ibl < 0 || std::size_t(part.ibl) >= frame.ibl_maps.size()))
      throw Error(std::string("frame description: ") + list + " part of primitive " + std::to_string(part.primitive) +
                  " names IBL map " + std::to_string(part.ibl) + " of " + std::to_string(frame.ibl_maps.size()));
  };
  const GpuLightmaps* lightmaps = scene.lightmaps();
  auto check_lightmap = [&](const DrawPart& part, const char* list) {
    if (part.lightmap == kNoLightmap) return;
    if (!lightmaps || part.lightmap < 0 || std::size_t(part.lightmap) >= lightmaps->part_first.size())
      throw Error(std::string("frame description: ") + list + " part of primitive " + std::to_string(part.primitive) +
                  " names lightmap part " + std::to_string(part.lightmap) + " of " +
                  std::to_string(lightmaps ? lightmaps->part_first.size() : 0) + " (the scene's lightmaps)");
    if (lightmaps->part_first[std::size_t(part.lightmap)] < 0 || part.skinned_vertex_offset != kSceneVertices)
      throw Error(std::string("frame description: ") + list + " part of primitive " + std::to_string(part.primitive) +
                  " cannot be drawn with lightmap part " + std::to_string(part.lightmap) +
                  (part.skinned_vertex_offset != kSceneVertices ? ": it is skinned" : ": it has no per-vertex UVs"));
  };
  for (const DrawPart& part : frame.opaque) check_lightmap(part, "opaque");
  for (const DrawPart& part : frame.weapon) check_lightmap(part, "weapon");
  for (const DrawPart& part : frame.opaque) check_ibl(part, "opaque");
  for (const DrawPart& part : frame.weapon) check_ibl(part, "weapon");
  for (const TransparentPart& t : frame.transparent) check_ibl(t.part, "transparent");
  for (const DrawPart& part : frame.opaque) check(part, "opaque");
  for (const DrawPart& part : frame.weapon) check(part, "weapon");
  for (const TransparentPart& t : frame.transparent) check(t.part, "transparent");
  if (frame.particle_vertices.size() % 4 != 0)
    throw Error("frame description: " + std::to_string(frame.particle_vertices.size()) +
                " particle vertices, not four per quad");
  const uint64_t quads = frame.particle_vertices.size() / 4;
  for (std::size_t i = 0; i < frame.particles.size(); ++i) {
    const ParticleBatch& b = frame.particles[i];
    if (uint64_t(b.first_quad) + b.quad_count > quads || !std::isfinite(b.softness) || b.softness < 0.0f)
      throw Error("frame description: particle batch " + std::to_string(i) + " draws quads " +
                  std::to_string(b.first_quad) + ".." + std::to_string(uint64_t(b.first_quad) + b.quad_count) + " of " +
                  std::to_string(quads) + " with softness " + std::to_string(b.softness) +
                  " (it must be finite and at least 0)");
  }
  const std::size_t kinds = decals.kind_count();
  for (std::size_t i = 0; i < frame.decals.size(); ++i) {
    const Decal& decal = frame.decals[i];
    if (decal.material >= kinds)
      throw Error("frame description: decal " + std::to_string(i) + " is of kind " + std::to_string(decal.material) +
                  ", and the renderer's decal set has " + std::to_string(kinds) +
                  (kinds == 0 ? " (none was given: DeferredRenderer::set_decals)" : ""));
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
  const SunShadow& sun_shadow = frame.sun_shadow;
  if (sun_shadow.count > kMaxCascades)
    throw Error("frame description: " + std::to_string(sun_shadow.count) + " sun cascades, at most " +
                std::to_string(kMaxCascades));
  if (sun_shadow.count > 0 && sun_shadow.sun >= frame.suns.size())
    throw Error("frame description: sun shadow names sun " + std::to_string(sun_shadow.sun) + " of " +
                std::to_string(frame.suns.size()));
  for (uint32_t c = 0; c < sun_shadow.count; ++c)
    for (const DrawPart& part : sun_shadow.parts[c]) check(part, "a sun cascade");
}

DeferredRenderer::DeferredRenderer(const Context& ctx, const PipelineCache& cache, const RendererDesc& desc)
    : width_(desc.width), height_(desc.height) {
  if (desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384)
    throw Error("renderer size " + std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                " is outside 1..16384");
  if (desc.frames_in_flight == 0 || desc.frames_in_flight > kMaxFramesInFlight)
    throw Error("renderer: " + std::to_string(desc.frames_in_flight) + " frames in flight, outside 1.." +
                std::to_string(kMaxFramesInFlight));
  impl_ = std::make_unique<Impl>(ctx, cache, desc);
  impl_->create_targets(width_, height_);
}

DeferredRenderer::~DeferredRenderer() {
  if (impl_) vkDeviceWaitIdle(impl_->core.ctx.device());
}

std::unique_ptr<GpuScene> DeferredRenderer::upload(const SceneAsset& asset, const LightmapSet* lightmaps,
                                                   LightmapFormat format) const {
  auto scene = std::make_unique<GpuScene>(impl_->core.ctx, asset, impl_->core.material_layout, impl_->core.material_sampler);
  if (lightmaps) scene->upload_lightmaps(impl_->core.ctx, *lightmaps, format);
  return scene;
}

FrameTicket DeferredRenderer::submit(const FrameDescription& frame, const GpuScene& scene, const Capture& capture) {
  const Impl::Target t{impl_->core.output.handle(), impl_->core.output.view(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                       true, VK_NULL_HANDLE, VK_NULL_HANDLE, nullptr};
  return impl_->submit(frame, scene, width_, height_, t, settings_, capture);
}

FrameTicket DeferredRenderer::submit_to(const FrameDescription& frame, const GpuScene& scene,
                                        const ExternalTarget& target) {
  if (!impl_->output.has_external_format())
    throw Error("render_to() needs RendererDesc::external_format set when the renderer is made");
  Impl::Target t{target.image, target.view, target.final_layout, false, target.wait, target.signal, &target.overlay};
  const uint32_t tw = target.width ? target.width : width_, th = target.height ? target.height : height_;
  if (tw != width_ || th != height_) {  // dynamic resolution: render small, blit onto the target
    if (tw < width_ || th < height_)
      throw Error("submit_to: a " + std::to_string(tw) + "x" + std::to_string(th) + " target is smaller than the " +
                  std::to_string(width_) + "x" + std::to_string(height_) + " render (resize() to it instead)");
    if (!target.transfer_dst)
      throw Error("submit_to: a target larger than the render needs transfer-destination usage (ExternalTarget::transfer_dst)");
    const Image& display = impl_->upscale.display(width_, height_, impl_->core.desc.external_format);
    t.image = display.handle();
    t.view = display.view();
    t.present = target.image;
    t.present_w = tw;
    t.present_h = th;
  }
  return impl_->submit(frame, scene, width_, height_, t, settings_, Capture{});
}

FrameResult DeferredRenderer::finish(FrameTicket ticket) { return impl_->finish(ticket); }

void DeferredRenderer::wait_idle() { impl_->wait_idle(); }

void DeferredRenderer::retire(std::shared_ptr<const void> object) {
  bool pending = false;
  for (uint32_t s = 0; s < impl_->core.frames_in_flight; ++s) pending |= impl_->in_flight[s].pending;
  if (pending) impl_->retired.emplace_back(impl_->next_serial - 1, std::move(object));
}

uint32_t DeferredRenderer::frames_in_flight() const { return impl_->core.frames_in_flight; }

FrameStats DeferredRenderer::render(const FrameDescription& frame, const GpuScene& scene) {
  return finish(submit(frame, scene)).stats;
}

FrameStats DeferredRenderer::render_to(const FrameDescription& frame, const GpuScene& scene,
                                       const ExternalTarget& target) {
  return finish(submit_to(frame, scene, target)).stats;
}

void DeferredRenderer::add_pass(std::unique_ptr<PassModule> pass) { impl_->extra_passes.push_back(std::move(pass)); }

std::string DeferredRenderer::frame_graph_dot() const { return impl_->graph.to_dot(); }

HostImage DeferredRenderer::read_output() const {
  HostImage image{width_, height_, 4, PixelType::u8, {}};
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * 4;
  const Buffer readback = impl_->read_image(impl_->core.output.handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                                            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, width_, height_, size);
  image.pixels.resize(size);
  std::memcpy(image.pixels.data(), readback.mapped(), size);
  return image;
}

HostImage DeferredRenderer::read_gbuffer(uint32_t target) {
  if (target >= kGBufferTargets) throw Error("read_gbuffer: no render target " + std::to_string(target));
  HostImage image;
  image.width = width_;
  image.height = height_;
  // The talk's targets are all 32 bits per texel (RT1 two f16); the reference mode's RT0 is four
  // f16 and its RT1 two f32.
  const bool ref = impl_->core.reference;
  image.channels = target == 1 ? 2 : 4;
  image.type = target == 1 ? (ref ? PixelType::f32 : PixelType::f16) : (target == 0 && ref ? PixelType::f16 : PixelType::u8);
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * image.bytes_per_pixel();
  // Every frame leaves the targets sampled (the graph's final state for them).
  const Buffer readback = impl_->read_image(impl_->core.resolved(target).handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, width_, height_, size);
  image.pixels.resize(size);
  std::memcpy(image.pixels.data(), readback.mapped(), size);
  return image;
}

std::vector<float> DeferredRenderer::read_depth() {
  const Image& depth = impl_->core.resolved_depth();
  const VkDeviceSize size = VkDeviceSize(width_) * height_ * 4;  // D24 copies as 32-bit texels, D32 as float
  // Every frame leaves depth in the lighting layout (the graph's final state for it).
  const Buffer readback = impl_->read_image(depth.handle(), depth.aspect(), kLightingDepthLayout, width_, height_, size);
  std::vector<float> values(std::size_t(width_) * height_);
  const auto* texels = static_cast<const uint32_t*>(readback.mapped());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (impl_->core.depth_format == VK_FORMAT_D24_UNORM_S8_UINT) {
      values[i] = float(texels[i] & 0xFFFFFFu) / float(0xFFFFFF);
    } else {
      std::memcpy(&values[i], &texels[i], 4);
    }
  }
  return values;
}

std::vector<uint16_t> DeferredRenderer::read_cascade_map() {
  const VkDeviceSize size = VkDeviceSize(kShadowSize) * kShadowSize * sizeof(uint16_t);
  const Buffer readback = impl_->read_image(impl_->sun.cascade_map().handle(), VK_IMAGE_ASPECT_DEPTH_BIT,
                                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, kShadowSize, kShadowSize, size);
  std::vector<uint16_t> texels(std::size_t(kShadowSize) * kShadowSize);
  std::memcpy(texels.data(), readback.mapped(), size);
  return texels;
}

void DeferredRenderer::set_decals(const DecalSet& set) {
  if (set.kinds.empty() || set.size == 0) throw Error("decal set: no kinds");
  if (set.kinds.size() > 256) throw Error("decal set: " + std::to_string(set.kinds.size()) + " kinds, at most 256");
  impl_->decals.upload(set);
}

void DeferredRenderer::resize(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0 || (width == width_ && height == height_)) return;
  impl_->wait_idle();  // the frames in flight use the old targets
  width_ = width;
  height_ = height;
  impl_->create_targets(width, height);
  impl_->upscale.release();
}

std::size_t DeferredRenderer::gbuffer_bytes() const {
  // Four 32-bit targets and the depth-stencil per sample (the reference mode's wider formats
  // aside), and multisampled their 1x resolves.
  const std::size_t samples = impl_->core.samples;
  return std::size_t(width_) * height_ * 4 * (kGBufferTargets + 1) * (samples + (samples > 1 ? 1 : 0));
}

}  // namespace halogen::render
