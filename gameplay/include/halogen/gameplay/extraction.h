// FrameExtractor: the extraction jobs. Reads the ECS render components (MeshRenderer,
// SkinnedMesh, LightComponent, SunComponent with their WorldTransform) and builds the
// plain-data FrameDescription the Vulkan backend consumes:
//   1. gather   packed component arrays -> flat arrays (entity order = the ECS packed order);
//               every skinned mesh's vertices are copied (parallel_for) into the frame's
//               skinned_vertices in that order, and its DrawParts point there
//   2. cull     parallel_for: each object's double matrices interpolated between ticks and made
//               relative to the frame's origin (the camera: ExtractionSettings::camera_relative),
//               in double, then float; bounding spheres of objects and lights against the view
//               frustum (a skinned mesh's sphere comes from this frame's skinned bounds)
//   3. build    parallel_for: each visible object's DrawTree is walked for the main pass into
//               a per-chunk display list; chunks are concatenated in order, so the result is
//               identical for any worker count
//   4. shadows  per visible shadow-casting light whose shadow has not faded out: its own
//               culling job (a spot's frustum, a point light's sphere), small objects skipped,
//               DrawTrees walked for the shadow pass into the light's ShadowList
//   5. decals  visible DecalComponents as projection boxes, oldest first, lifetime fade applied
//   6. cascades the first shadow-casting sun: its stabilised cascades (render/cascades.h), and
//               per cascade a culling job keeping casters inside it or between it and the sun
//   8. ibl      started after the cull as one job of its own, running beside steps 3 to 6 (the
//               talk's "generated on SPUs in parallel to other rendering tasks"): per visible
//               object without lightmaps (MeshRenderer::lightmaps) or with transparent parts
//               (the forward pass draws no lightmaps) and per weapon part, the four nearest ProbeComponents (render::ProbeIndex, rebuilt when the
//               probes change) blended (render::blend_probes) with the ambient term, turned
//               into view space and encoded as the 8x8 map (render/ibl.h), a parallel_for over
//               the objects; an object whose lookup point, the view's rotation and the probes
//               are all as last frame keeps last frame's map. Waited for at the end, when each
//               DrawPart gets its map's index. No ProbeComponent: no job, no maps.
//   7. post     the override (set_post_override), else the first enabled
//               PostProcessComponent; with colour correction on, its near
//               and far curves baked into the frame's LUTs by a parallel_for over the LUTs'
//               slices (the talk's "per-frame LUT textures generated on SPU"); frame_index
//               is the count of frames this extractor has made (the film grain's seed)
// Scratch arrays persist across frames, so a steady frame allocates nothing new.
// Must run inside a job (JobScheduler::run_main).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/render/culling.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/frame.h"
#include "halogen/render/ibl.h"
#include "halogen/render/particles.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {

struct SkinnedMesh;               // components.h
struct ParticleEmitterComponent;  // particles.h

struct CameraView {
  glm::dmat4 world{1.0};  // camera -> world (looks down its local -Z)
  float yfov = 1.0f;
  float aspect = 16.0f / 9.0f;
  float znear = 0.05f;
  float zfar = 200.0f;
  // Last frame's camera, for motion vectors: its placement and projection (has_prev false:
  // this frame's camera is taken as last frame's too).
  glm::dmat4 prev_world{1.0};
  glm::mat4 prev_proj{1.0f};
  bool has_prev = false;
  // Where the displayed frame lies between the last two simulation ticks: 1 draws the latest
  // tick (WorldTransform::world), 0 the one before (prev_world). Moving objects and lights are
  // drawn at interpolate_ticks(prev_world, world, tick_alpha).
  float tick_alpha = 1.0f;
  // The image's height in pixels, which sets how fine a LOD the view needs (DrawContext::lod_bias
  // = pixel_height / render::kLodReferenceHeight); 0 means the reference height.
  float pixel_height = 0.0f;
  // false: LOD levels are picked from this frame alone, with no hysteresis and no memory kept
  // (replay frame checks: a checked frame depends on its tick only).
  bool lod_hysteresis = true;
};

// The display matrix between two ticks: a component-wise lerp. At 60 Hz a tick turns an object
// by a few degrees at most, where the lerp's shear is far below a pixel; alpha < 0 extrapolates
// backwards (the motion-vector origin of an interpolated frame).
glm::dmat4 interpolate_ticks(const glm::dmat4& prev, const glm::dmat4& current, double alpha);

// The projection box of a decal at `position` (render::Decal::box): the unit cube scaled to
// size x size x depth, its +Z along the surface normal.
glm::mat4 decal_box(const glm::vec3& position, const DecalComponent& decal);

// `world` relative to `origin` (its translation minus the origin, in double), as the renderer's
// float matrix.
glm::mat4 relative_to(const glm::dmat4& world, const glm::dvec3& origin);

// A lightmapped object's parts (FrameExtractor::set_lightmaps): per primitive of its draw tree
// (the GpuScene's primitive index), the part of the level's render::LightmapSet it draws.
struct LightmapBinding {
  uint32_t primitive = 0;
  int32_t part = 0;
};

struct ExtractionSettings {
  std::size_t grain = 256;  // objects per job in the cull and build steps
  // The talk's "skip small objects: small in shadow map and on screen": an object is left out
  // of a light's shadow map when its bounding sphere covers less than this fraction of the
  // shadow map's height AND of the screen's height.
  float shadow_min_object_size = 0.02f;
  // Camera-relative rendering: the frame's origin (FrameDescription::origin) is the camera's
  // position, and every matrix and position is made relative to it in double before it becomes
  // float, so precision is the same wherever in the world the camera is. false: the origin is
  // the world's (positions far from it lose their low bits in float); kept as the measured
  // baseline of docs/STABILITY.md "Far from the origin".
  bool camera_relative = true;
  // Multiplies every view's LOD bias (> 1: finer levels longer). The sun's cascades pick LODs by
  // their own texels (a level's error within a cascade texel), not by the screen.
  float lod_bias = 1.0f;
  // Transparents sort, and pick their four lights, by each part's own primitive bounds
  // (FrameExtractor::set_primitive_bounds) instead of its object's: the pieces of one model
  // (a helmet's visor and lenses) then blend in the right order, at one bounds transform per
  // part. Skinned parts keep their object's bounds.
  bool transparent_per_primitive = false;
  // Step 8: objects without a lightmap lit by the level's probes (false: the ambient term).
  bool ibl = true;
  // The display list drawn nearest first (render::front_to_back_order: less overdraw for the
  // depth test to reject); false: in the objects' order (the measured baseline,
  // docs/BENCHMARKS.md "Front to back").
  bool front_to_back = true;
};

struct ExtractionStats {
  uint32_t objects = 0;
  uint32_t objects_culled = 0;
  uint32_t draw_parts = 0;
  uint32_t lights = 0;          // enabled local lights
  uint32_t lights_culled = 0;   // outside the view frustum
  uint32_t suns = 0;
  uint32_t shadow_lists = 0;            // shadow-casting lights given a shadow map this frame
  uint32_t shadow_parts = 0;            // DrawParts in all shadow lists
  uint32_t shadow_objects_culled = 0;   // outside a light's frustum (summed over lights)
  uint32_t shadow_objects_small = 0;    // skipped as small in the map and on screen
  uint32_t cascade_parts = 0;           // DrawParts in all sun cascades
  uint32_t cascade_objects_culled = 0;  // outside a cascade (summed over cascades)
  uint32_t cascade_objects_small = 0;   // skipped as small in the cascade and on screen
  uint32_t decals = 0;                  // in the frame
  uint32_t decals_culled = 0;           // outside the view, or faded out
  uint32_t weapon_parts = 0;            // DrawParts of the weapon view-model
  uint32_t transparent_parts = 0;       // alpha-blended DrawParts in view (FrameDescription::transparent)
  uint32_t particle_emitters = 0;       // emitters with live particles in view (one ParticleBatch each)
  uint32_t particle_emitters_culled = 0;  // emitters with live particles outside the view
  uint32_t particles = 0;               // quads generated (FrameDescription::particle_vertices / 4)
  uint32_t probes = 0;                  // ProbeComponents the IBL job looked in
  uint32_t ibl_objects = 0;             // objects (and weapon parts' objects) given an IBL map
  uint32_t ibl_maps_reused = 0;         // of those, maps kept from last frame (nothing changed)
  uint32_t lod_coarser_objects = 0;     // drawn in the main view from a LOD below the finest
  uint32_t cascade_lod_coarser_objects = 0;  // the same, summed over the cascades
};

// Bakes `c`'s near and far LUTs (lut_size^3 each, render::bake_color_lut) as jobs: one
// parallel_for over both LUTs' blue slices, `slices_per_job` each. Identical for any worker
// count (each texel is written by one job, from the curves alone). Must run inside a job.
void bake_color_luts(jobs::JobScheduler& scheduler, render::ColorCorrection& c, std::size_t slices_per_job = 4);

class FrameExtractor {
 public:
  explicit FrameExtractor(ExtractionSettings settings = {}) : settings_(settings) {
    if (settings_.grain == 0) settings_.grain = 1;
  }

  const ExtractionSettings& settings() const { return settings_; }
  void set_settings(ExtractionSettings settings) {
    settings_ = settings;
    if (settings_.grain == 0) settings_.grain = 1;
  }

  // Post-processing used instead of the ECS's PostProcessComponent (nullopt: the ECS's): the
  // sandbox's --post and its overlay, which change the look without touching the simulation's
  // state (replays and their state hashes stay valid).
  void set_post_override(std::optional<render::PostProcess> post) { post_override_ = std::move(post); }
  std::optional<render::PostProcess>& post_override() { return post_override_; }
  // Each DrawPart primitive's object-space bounds (render::primitive_bounds of the level's
  // asset), for ExtractionSettings::transparent_per_primitive.
  void set_primitive_bounds(std::vector<render::Bounds> bounds) { primitive_bounds_ = std::move(bounds); }
  // The level's ambient light, which the IBL blends toward where no probe reaches (and an
  // unbaked probe stands for). The caller still sets FrameDescription::ambient, which lights
  // everything without IBL.
  void set_ambient(const glm::vec3& ambient) { ambient_ = ambient; }
  // The level's lightmapped objects' bindings, indexed by MeshRenderer::lightmaps: their
  // DrawParts name their lightmap part (DrawPart::lightmap) and get no IBL.
  void set_lightmaps(std::vector<std::vector<LightmapBinding>> bindings) { lightmap_bindings_ = std::move(bindings); }

  // `trees` is the level's DrawTree library that MeshRenderer::draw_tree indexes.
  void extract(jobs::JobScheduler& scheduler, const ecs::Registry& registry, std::span<const render::DrawTree> trees,
               const CameraView& camera, render::FrameDescription& frame, ExtractionStats& stats);

 private:
  struct Object {
    const glm::dmat4* world;  // the ECS's WorldTransform
    const glm::dmat4* prev_world;
    uint32_t tree;
    const SkinnedMesh* skinned;  // null: drawn from the scene's vertices
    int32_t skinned_base;                // its first vertex in FrameDescription::skinned_vertices
    uint32_t flags;                      // OR-ed into its DrawParts (kDrawNoDecals)
    bool moved;                          // world != prev_world: it moved during the last tick
    int32_t lightmaps;                   // MeshRenderer::lightmaps: no IBL when >= 0
  };
  // Object i's display matrix (placed_[2 i]) and motion-vector origin (placed_[2 i + 1]) in the
  // frame's space: relative to the origin, between the ticks.
  void place(const Object& object, double alpha, const glm::dvec3& origin, glm::mat4* out) const;
  // Points the DrawParts [first, end) of `object` at its skinned vertices.
  static void use_skinned_vertices(const Object& object, std::vector<render::DrawPart>& parts, std::size_t first);
  void build_shadow_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                         const render::DrawContext& screen, const glm::dvec3& origin, render::LocalLight& light,
                         render::FrameDescription& frame, ExtractionStats& stats);
  // ShadowList::cache_key of `list` (its parts' objects in shadow_part_objects_): the light in
  // world space and each caster's primitive and ECS world transform; 0 if a caster moved during
  // the last tick or is skinned.
  uint64_t shadow_cache_key(const render::LocalLight& light, const glm::dvec3& origin, const render::ShadowList& list) const;
  // `lod_memory`: one byte per object, the last pick of each object's LOD in this view (null: no
  // hysteresis).
  // `part_objects`: when given, the object of each part appended to `out`.
  template <class Classify>
  void build_display_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                          const render::DrawContext& lod_ctx, const Classify& classify, bool casters_only,
                          std::vector<render::DrawPart>& out, uint32_t& culled, uint32_t& small, const char* step,
                          uint8_t* lod_memory = nullptr, std::vector<uint32_t>* part_objects = nullptr);
  // The main list nearest first (settings_.front_to_back), part_objects_ with it.
  void order_front_to_back(render::FrameDescription& frame);
  // Moves the main list's kDrawTransparent parts into frame.transparent: per part, jobs pick its
  // four lights at its object's bounds and its view depth; then back to front.
  void extract_transparents(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                            render::FrameDescription& frame, ExtractionStats& stats);
  // Particles (extraction_particles.cpp): every visible emitter's live particles as lit,
  // camera-facing quads, in batches back to front; jobs per emitter (display positions, lights,
  // the back-to-front order of an alpha-blended emitter) and per chunk of quads (corners, their
  // lighting).
  void extract_particles(jobs::JobScheduler& scheduler, const ecs::Registry& registry, const render::Frustum& frustum,
                         double alpha, const glm::dvec3& origin, render::FrameDescription& frame,
                         ExtractionStats& stats);
  // Step 8 (extraction_ibl.cpp): prepare_ibl gathers the probes (rebuilding the index when they
  // changed) and picks the objects and their lookup points; false: nothing to do. run_ibl is
  // the job's body (a parallel_for over the objects); finish_ibl points every DrawPart of those
  // objects at its map.
  bool prepare_ibl(const ecs::Registry& registry, std::span<const render::DrawTree> trees, double alpha,
                   render::FrameDescription& frame, ExtractionStats& stats);
  void run_ibl(jobs::JobScheduler& scheduler, render::FrameDescription& frame);
  // The world-space SH of the probes' blend at `point` (with `ambient`, sh_constant of the
  // level's ambient, where no probe reaches): an IBL object's, and a lit particle emitter's.
  // Only while probes_ready_ (prepare_ibl has indexed this frame's probes); read-only, so the
  // IBL job and the particles' jobs call it side by side.
  render::Sh9 blend_probes_at(const glm::dvec3& point, const render::Sh9& ambient) const;
  void finish_ibl(render::FrameDescription& frame, ExtractionStats& stats);
  void build_cascade_list(jobs::JobScheduler& scheduler, std::span<const render::DrawTree> trees,
                          const render::DrawContext& screen, uint32_t cascade, bool hysteresis,
                          render::FrameDescription& frame, ExtractionStats& stats);

  ExtractionSettings settings_;
  std::vector<uint8_t> keep_;                                // per object, in build_display_list
  std::vector<Object> objects_;
  uint64_t frames_extracted_ = 0;  // the next frame's PostProcess::frame_index
  std::optional<render::PostProcess> post_override_;
  std::vector<Object> weapon_objects_;  // WeaponViewModel entities, drawn by the weapon pass
  struct DecalOrder {
    float age;
    ecs::Entity entity;
    uint32_t slot;
  };
  std::vector<DecalOrder> decal_order_;
  std::vector<render::Decal> decals_sorted_;
  std::vector<glm::mat4> placed_;         // per object: display and motion-origin matrices (place())
  std::vector<glm::mat4> weapon_placed_;  // the same for weapon_objects_
  std::vector<uint32_t> skinned_objects_;
  std::vector<glm::vec4> object_spheres_;
  std::vector<uint8_t> object_visible_;
  // Per object, the LOD level last drawn in the main view and in each cascade (their hysteresis).
  // Indexed like objects_ (the ECS packed order): an entity added or removed shifts the later
  // objects' memories, which costs at most one frame's hysteresis, never a wrong frame.
  std::vector<uint8_t> lod_main_;
  std::array<std::vector<uint8_t>, render::kMaxCascades> lod_cascade_;
  std::vector<std::vector<render::DrawPart>> chunk_parts_;  // per job, in build_display_list
  std::vector<std::vector<uint32_t>> chunk_objects_;        // per job: the object of each part
  std::vector<uint32_t> part_objects_;                      // the main list's parts' objects
  std::vector<uint32_t> shadow_part_objects_;               // the shadow list being built's
  std::vector<std::pair<float, uint32_t>> draw_order_;      // order_front_to_back's scratch
  std::vector<render::DrawPart> sorted_parts_;
  std::vector<uint32_t> sorted_objects_;
  std::vector<uint32_t> transparent_objects_;               // frame.transparent's parts' objects
  std::vector<render::Bounds> primitive_bounds_;            // set_primitive_bounds
  std::vector<render::LocalLight> lights_;
  std::vector<glm::vec4> light_spheres_;
  std::vector<uint8_t> light_visible_;
  // extract_particles: the visible emitters, and per quad (emitters in registry order, each's
  // particles in its own order) the particle's display position and view depth, and which of its
  // emitter's quads draws it.
  struct VisibleEmitter {
    const ParticleEmitterComponent* emitter;
    uint32_t first_quad;
    float view_depth;
    render::ParticleLights lights;  // its four, prepared for its corners
    glm::vec3 bounds_min, bounds_max;  // frame space, the quads' corners inside (ParticleBatch)
    // With probes, its IBL at each corner of its quads (render::particle_ibl_corners), added to
    // lights.base (then the sun alone); zero without (lights.base holds the ambient term).
    std::array<glm::vec3, 4> prebaked;
  };
  std::vector<VisibleEmitter> particle_emitters_;
  std::vector<uint32_t> emitter_first_quads_;  // particle_emitters_[i].first_quad, for the quads' jobs
  std::vector<glm::vec3> particle_positions_;
  std::vector<float> particle_depths_;
  std::vector<uint32_t> particle_order_;
  std::vector<uint64_t> particle_keys_;  // an alpha emitter's sort: far first, then particle order
  glm::vec3 ambient_{0.03f};
  std::vector<std::vector<LightmapBinding>> lightmap_bindings_;
  // Step 8: the probes as last gathered (sites and coefficients), their index, and a version
  // counted up whenever they change; per IBL object its lookup point (world, double) and map
  // slot, and per object index the cache of its last map (the inputs it was made from).
  std::vector<render::ProbeSite> probe_sites_, probe_sites_next_;
  std::vector<render::Sh9> probe_sh_, probe_sh_next_;
  render::ProbeIndex probe_index_;
  uint64_t probes_version_ = 0;
  glm::vec3 probes_ambient_{0.0f};  // the ambient term the version's maps blended toward
  struct IblObject {
    glm::dvec3 point;
    uint32_t cache;  // index into ibl_cache_ (objects, then the weapon's objects)
  };
  std::vector<IblObject> ibl_objects_;
  bool probes_ready_ = false;              // this frame's probes indexed (prepare_ibl)
  std::vector<uint8_t> tree_transparent_;  // per DrawTree: it has a kDrawTransparent part
  std::vector<int32_t> object_ibl_, weapon_ibl_;  // per object: its map, or render::kNoIbl
  struct IblCache {
    glm::dvec3 point{0.0};
    glm::mat3 rotation{0.0f};
    uint64_t version = 0;  // 0: empty
    render::Sh9 sh;
    render::IblMap map{};
  };
  std::vector<IblCache> ibl_cache_;
  glm::mat3 ibl_rotation_{1.0f};
  std::atomic<uint32_t> ibl_reused_{0};
};

}  // namespace halogen::gameplay
