// FrameDescription: everything the Vulkan backend needs to draw one frame, as plain data.
// Extraction jobs build it from the ECS (or a test builds it by hand); the backend reads only
// this and the GPU resources it names, never game or ECS state.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "halogen/render/ibl.h"
#include "halogen/render/post.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

struct View {
  // "World" in this file is the frame's space: the world relative to FrameDescription::origin.
  glm::mat4 view{1.0f};  // world -> view (right-handed, camera looks down -Z)
  glm::mat4 proj{1.0f};  // view -> clip (Vulkan: depth 0..1, Y down), no jitter
  glm::mat4 prev_view_proj{1.0f};  // last frame's camera and projection, in this frame's space
  float znear = 0.1f;
  float zfar = 100.0f;
  // The weapon view-model's own projection (its field of view, a near plane much closer than
  // the world's), drawn into the first kWeaponDepthEnd of the depth range; last frame's
  // view * weapon projection for its motion vectors. make_view sets both (kWeaponNear/Far).
  glm::mat4 weapon_proj{1.0f};
  glm::mat4 prev_weapon_view_proj{1.0f};
};

constexpr float kWeaponNear = 0.01f;  // metres: the view-model never clips against this
constexpr float kWeaponFar = 4.0f;

enum DrawFlags : uint32_t {
  kDrawShadowCaster = 1u << 0,
  kDrawDoubleSided = 1u << 1,
  kDrawAlphaMask = 1u << 2,
  // Moving objects: decals never land on them (the geometry pass leaves their stencil 0, the
  // decal pass draws only where it is kDecalReceiverStencil). The weapon never receives decals.
  kDrawNoDecals = 1u << 3,
  // An alpha-blended material (MaterialAsset::alpha_blend): drawn in the forward transparent
  // pass, never into the G-buffer or a shadow map. Extraction moves these parts out of the
  // display list into FrameDescription::transparent.
  kDrawTransparent = 1u << 4,
};

constexpr int32_t kSceneVertices = -1;
constexpr int32_t kNoIbl = -1;
constexpr int32_t kNoLightmap = -1;

// One DrawPart of the talk: geometry + material (shader and its inputs) + flags + constants.
// `primitive` and `material` index the GpuScene the frame is rendered with.
struct DrawPart {
  uint32_t primitive = 0;
  uint32_t material = 0;
  uint32_t flags = 0;
  glm::mat4 world{1.0f};
  glm::mat4 prev_world{1.0f};
  // kSceneVertices: the primitive's vertices in the GpuScene. >= 0: this frame's skinned
  // vertices, FrameDescription::skinned_vertices[offset, offset + the primitive's vertex
  // count), indexed by the primitive's own (scene) indices.
  int32_t skinned_vertex_offset = kSceneVertices;
  // kNoIbl: the pre-baked light is the frame's ambient term. >= 0: the part's object is lit by
  // the level's probes through FrameDescription::ibl_maps[ibl] (and ibl_sh[ibl]).
  int32_t ibl = kNoIbl;
  // kNoLightmap, or the part of the GpuScene's lightmaps (LightmapSet::parts) it draws: its
  // pre-baked light and sun occlusion per texel (static, unskinned parts). Takes precedence over
  // `ibl`.
  int32_t lightmap = kNoLightmap;
};

// A transparent DrawPart and what the forward pass needs for it: the talk's "four uberlights"
// (indices into FrameDescription::lights, the most important first, kNoLight where there are
// fewer; render::pick_transparent_lights) and its sort key.
constexpr uint32_t kTransparentLights = 4;
constexpr uint32_t kNoLight = 0xFFFFFFFFu;
struct TransparentPart {
  DrawPart part;
  std::array<uint32_t, kTransparentLights> lights{kNoLight, kNoLight, kNoLight, kNoLight};
  float view_depth = 0.0f;  // of the object's bounds' centre: the list is drawn largest first
};

// Particles (particles.h): one corner of a particle's quad, as the particle pass's vertex input reads it (24 bytes:
// 100k particles are 9.6 MB a frame).
struct ParticleVertex {
  glm::vec3 position{0.0f};  // frame space
  uint32_t uv = 0;           // unorm16 x 2: the atlas coordinates
  // half x 4: the premultiplied light (rgb: colour x light x coverage) and the coverage (a),
  // which is 0 for an additive particle (it adds light and hides nothing).
  std::array<uint32_t, 2> color{};
};
static_assert(sizeof(ParticleVertex) == 24);

// One emitter's visible particles: quads [first_quad, first_quad + quad_count) of
// FrameDescription::particle_vertices (four vertices each), back to front within it when it
// blends by alpha.
struct ParticleBatch {
  uint32_t first_quad = 0;
  uint32_t quad_count = 0;
  float view_depth = 0.0f;  // of its bounds' centre: batches are drawn largest first
  // Metres: a particle fades out over this distance in front of the surface behind it, instead
  // of cutting a hard line where it meets it (0: the hard line).
  float softness = 0.0f;
  // Frame space, every quad's corners inside (extraction: the emitter's particle bounds grown
  // by its largest particle and one tick's motion). The low-resolution passes draw only inside
  // the batches' screen rectangle. Empty (min > max): unknown, the whole screen.
  glm::vec3 bounds_min{1.0f}, bounds_max{-1.0f};
};

constexpr uint32_t kMaxCascades = 4;
constexpr uint32_t kCascadeSize = 512;  // texels; cascade c is tile (c % 2, c / 2) of one 1024x1024 D16 map

// The artist's settings of a sun's cascaded shadow maps (docs/RENDERING.md, "Sun shadows").
struct CascadeSettings {
  uint32_t count = 4;             // 1..kMaxCascades
  float shadow_distance = 60.0f;  // view depth where the last cascade ends (clamped to the far plane)
  // Split distances: the far view depth of each cascade, increasing, the last one at most
  // shadow_distance. All zero: the practical split scheme, lambda between linear (0) and
  // logarithmic (1) splits.
  std::array<float, kMaxCascades> splits{};
  float split_lambda = 0.75f;
  // The talk's stabilisation: light matrix from the bounding sphere of the cascade's slice,
  // projected world origin snapped to a texel corner. false: the naive tight fit (for the
  // shimmer comparison).
  bool stabilize = true;
};

struct DirectionalLight {
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // world space, the way the light travels
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  bool cast_shadows = false;  // real-time cascaded shadows (the first casting sun of a frame)
  CascadeSettings cascades;
};

// One frame's cascaded shadow maps of a sun (built by compute_sun_shadow, display lists by the
// extraction jobs). The sun's light is min(real-time shadow, G-buffer sun occlusion).
struct SunShadow {
  uint32_t sun = 0;    // index into FrameDescription::suns
  uint32_t count = 0;  // cascades; 0: no real-time sun shadow this frame
  std::array<float, kMaxCascades> split_far{};        // view depth where cascade c ends
  std::array<glm::mat4, kMaxCascades> view_proj{};    // world -> cascade clip (orthographic)
  std::array<float, kMaxCascades> texel_world{};      // world size of one cascade texel
  // Stabilised cascades: the centre of cascade c in whole texels of the true world's light
  // space (the frame's origin added back in double); the cascade moved iff it changed. Zero
  // when CascadeSettings::stabilize is false.
  std::array<glm::dvec3, kMaxCascades> texel_centre{};
  std::array<std::vector<DrawPart>, kMaxCascades> parts;  // casters drawn into cascade c
};

// The background ("the skybox is drawn here"): a gradient from the horizon to the zenith (and
// to the ground below the horizon), with a disc for each sun. Drawn in the lighting pass over
// pixels no geometry covered. Disabled: those pixels keep FrameDescription::background.
struct Sky {
  bool enabled = false;
  glm::vec3 zenith{0.18f, 0.32f, 0.62f};
  glm::vec3 horizon{0.62f, 0.70f, 0.80f};
  glm::vec3 ground{0.20f, 0.19f, 0.18f};
  float sun_disc = 0.02f;  // angular radius of the suns' discs, radians (0: none)
};

enum class LocalLightType : uint8_t { point, spot };

// A point (sphere volume) or spot (cone volume) light. Attenuation is
// (1 - (d / radius)^2)^2: smooth, and exactly zero at the volume's edge.
struct LocalLight {
  LocalLightType type = LocalLightType::point;
  glm::vec3 position{0.0f};  // world space
  float radius = 1.0f;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // spot: the way the light travels
  float inner_angle = 0.3f;                // spot: half-angles in radians
  float outer_angle = 0.5f;
  // The talk's light optimisation: below this angular size on screen (radians) the light skips
  // stencil marking (its volume is shaded directly, the shader's attenuation bounds it).
  float min_marked_angular_size = 0.08f;
  // Shadows ("Render shadow map" in the talk): one 1024x1024 D16 map, reused for every casting
  // light in turn (spot: one projection; point: six cube faces in a 3x2 grid of tiles). The artist-set sizes decide: at angular sizes below
  // shadow_fade_start the shadow fades out, continuously, until shadow_off_size, below which
  // the light is non-shadow-casting (no shadow map is rendered for it).
  bool cast_shadows = false;
  float shadow_fade_start = 0.35f;  // radians on screen
  float shadow_off_size = 0.15f;
  int32_t shadow_list = -1;  // index into FrameDescription::shadow_lists, set by extraction
  // The shadow's fade (shadow_strength() at the light's angular size from the eye), set by
  // extraction when it decides whether the light gets a shadow list, so the renderer does not
  // compute it again; < 0: not set, the renderer computes it (frames built without extraction).
  float shadow_strength = -1.0f;
};

// The ranges a light's and a placement's values must lie in, wherever they come from (scene
// files, level extras, scripts): outside them a frame is wrong, not just odd (a radius of 1e38
// or a NaN scale turns it black). Inclusive bounds; angles are a spot's half-angles in degrees.
namespace limits {
inline constexpr float kMinLightRadius = 1e-4f;
inline constexpr float kMaxLightRadius = 1e6f;
inline constexpr float kMinLightIntensity = 0.0f;
inline constexpr float kMaxLightIntensity = 1e6f;
inline constexpr float kMinSpotOuterDegrees = 0.1f;
inline constexpr float kMaxSpotOuterDegrees = 89.0f;
inline constexpr float kMinScale = 1e-6f;
inline constexpr float kMaxScale = 1e6f;
}  // namespace limits

// What one shadow-casting light draws into the shadow map: its projection and the DrawParts
// its own culling jobs kept (the light's frustum; small objects skipped).
struct ShadowList {
  // 1: a spot light's projection over the whole map; 6: a point light's cube faces, each in a
  // 341x341 tile of a 3x2 grid inside the same 1024x1024 map (the cube-equivalent of the budget).
  uint32_t faces = 1;
  std::array<glm::mat4, 6> view_proj{};  // world -> light clip space, per face
  std::vector<DrawPart> parts;           // drawn into every face
  // Not 0: equal keys in two frames promise the same map (the same light and casters at the
  // same world places), so the renderer may keep it (RendererSettings::shadow_cache). The
  // frame's matrices cannot say so: they are camera-relative and change whenever the camera
  // moves. Extraction sets it (gameplay::FrameExtractor), 0 where a caster moves or is skinned.
  uint64_t cache_key = 0;
};

// A box-projected decal for the decal pass: the unit cube [-0.5, 0.5]^3 under `box` is the
// projection volume (its local -Z is the projection direction, into the surface; local X is
// the image's u, local Y its up); `material` is the kind, an index into the renderer's
// DecalSet; `opacity` already holds the lifetime fade.
struct Decal {
  glm::mat4 box{1.0f};
  uint32_t material = 0;
  float opacity = 1.0f;
};

struct FrameDescription {
  // Where the frame's world space lies in the true world: every matrix and position below is
  // relative to it (extraction puts it at the camera, so the view has no translation and floats
  // keep their precision far from the world's origin). The renderer does not read it; extraction
  // uses it where the true world matters, the sun cascades' texel snapping (compute_sun_shadow).
  glm::dvec3 origin{0.0};
  View view;
  std::vector<DrawPart> opaque;
  std::vector<DirectionalLight> suns;
  std::vector<LocalLight> lights;
  std::vector<ShadowList> shadow_lists;
  std::vector<Decal> decals;  // visible decals, oldest first (drawn in this order)
  // The weapon view-model: drawn with View::weapon_proj into the first kWeaponDepthEnd of the
  // depth range, after the world and its decals; lit like the world (it casts no shadows).
  std::vector<DrawPart> weapon;
  // Alpha-blended parts, back to front (render::sort_back_to_front): drawn after the lighting in
  // the forward transparent pass, lit by their four lights, the first sun (unshadowed) and the
  // ambient term; they cast no shadows and receive no decals.
  std::vector<TransparentPart> transparent;
  // Particles (particles.h): every visible particle's quad, lit per vertex by extraction, in
  // batches back to front; drawn after the transparent parts (at RendererSettings'
  // particle_resolution), depth tested, faded at the surface behind them.
  std::vector<ParticleVertex> particle_vertices;
  std::vector<ParticleBatch> particles;
  // Image-based lighting (ibl.h): per object lit by the level's probes, its blend of the four
  // nearest turned into view space, as the talk's 8x8 map (what the geometry pass samples) and
  // as its nine coefficients (RendererSettings::ibl_map false: evaluated per pixel instead).
  // Indexed by DrawPart::ibl; both empty when no part has IBL.
  std::vector<IblMap> ibl_maps;
  std::vector<Sh9> ibl_sh;
  SunShadow sun_shadow;
  Sky sky;
  glm::vec3 ambient{0.03f};
  glm::vec3 background{0.0f};  // linear colour where nothing was drawn (and no sky)
  // Vertices written this frame by the skinning jobs (object space of their DrawParts), drawn
  // by DrawParts with a skinned_vertex_offset; uploaded into a per-frame vertex buffer.
  std::vector<Vertex> skinned_vertices;
  // Empty, or one per skinned vertex: its position last frame, for motion vectors (empty:
  // the skinned vertices move only with their DrawPart's world matrices).
  std::vector<glm::vec3> skinned_prev_positions;
  // Post-processing (post.h): all off by default, which leaves the output pass's image as it was.
  PostProcess post;
};

// Per-pass GPU time from timestamp queries, and what ran.
// One pass of the frame graph (DeferredRenderer lists every pass it has, recorded or not).
struct PassStats {
  std::string name;
  bool recorded = false;
  // Not recorded: why ("no work: no decals", "no consumer": nothing read what it writes).
  std::string culled;
  double gpu_ms = 0.0;  // timestamp queries around the pass, where the device has them
  // Observed: the device wrote the pass's two timestamps, so its commands were in the frame's
  // command buffer (a culled pass leaves its queries unavailable). false without timestamps.
  bool timed = false;
};

// What happened to each LocalLight of the frame (same order as FrameDescription::lights).
struct LightStats {
  // false: not shaded through stencil volumes (RendererSettings::lighting: another method, or
  // adaptive's tiled share, `tiled`).
  bool queried = false;
  bool tiled = false;          // shaded by the tiled compute pass (methods tiled and adaptive)
  // Occlusion query: the samples inside the volume, and as pixels (samples / FrameStats::
  // msaa_samples: a pixel the volume's edge crosses counts in part; equal at one sample).
  uint64_t lit_samples = 0;
  uint64_t lit_pixels = 0;
  // Multisampled: of those, the edge pixels (FrameStats::msaa_edge_pixels) it shaded per sample
  // (occlusion query around its per-sample draw); it shaded the others once. 0 at one sample.
  uint64_t pixels_per_sample = 0;
  bool marked = false;         // stencil-marked (false: small light, or camera inside)
  bool camera_inside = false;  // drawn with back faces, depth GREATER_EQUAL
  // Inferred on the CPU from the occlusion query, under conditional rendering: the query found
  // no pixel, so the light's shading and shadow map, predicated on it, are the device's to
  // skip. What the device did is the observed counts below.
  bool lit_nothing = false;
  bool shadowed = false;         // a shadow map was recorded for it (under its predicate)
  float shadow_strength = 0.0f;  // 1 full shadow, fading to 0 with the light's size on screen
  // Observed on the device (pipeline statistics queries; FrameStats::observed says whether the
  // device has them): the vertex and fragment shader invocations its shading draws ran (stencil
  // re-mark and shade, the weapon's second draw excluded), and the vertex shader invocations of
  // its shadow map's draws (0 without one). A light skipped by conditional rendering ran none.
  uint64_t shading_vertices = 0;
  uint64_t shading_fragments = 0;
  uint64_t shadow_vertices = 0;
};

struct FrameStats {
  std::vector<PassStats> passes;
  std::vector<LightStats> lights;
  uint32_t lights_submitted = 0;
  uint32_t lights_lit_nothing = 0;
  // Lights with a shadow shaded without it: the lighting method renders no local shadow maps
  // (RendererSettings::lighting tiled and forward).
  uint32_t lights_unshadowed = 0;
  // Lights with a NaN or infinite field: not drawn (a warning names the first, once).
  uint32_t lights_non_finite = 0;
  // forward_multi_pass: the (object, light) draws after the geometry pass;
  // forward_single_pass: the (object, light) pairs the geometry pass shaded.
  uint32_t forward_light_pairs = 0;
  uint32_t tiles = 0;  // tiled: the compute workgroups (16x16 pixel tiles) dispatched
  // Lights the tiled compute pass shaded (all of them with the tiled method; with adaptive, the
  // frame's choice: 0 when it took stencil volumes for every light).
  uint32_t lights_tiled = 0;
  // The tiled pass's light evaluations: a light at a pixel (multisampled: at each sample of an
  // edge pixel, or once for a pixel whose samples agree), counted by the shader.
  uint64_t tiled_pixel_lights = 0;
  uint32_t shadow_maps = 0;          // shadow passes recorded
  // Of those, the ones whose light lit nothing (inferred, like LightStats::lit_nothing: left to
  // conditional rendering to skip; LightStats::shadow_vertices is what the device ran).
  uint32_t shadow_maps_lit_nothing = 0;
  // Of those, the ones copied from a map kept from an earlier frame (RendererSettings::shadow_cache).
  uint32_t shadow_maps_reused = 0;
  uint32_t shadow_draws = 0;
  uint32_t cascades = 0;            // sun shadow cascades rendered
  // Inferred on the CPU: the sun-reach query counted no pixel that can receive the sun (its
  // G-buffer occlusion is 0 everywhere: an interior view), so the cascades' draws, predicated
  // on it, are the device's to skip; cascade_vertices is what it ran.
  bool cascades_lit_nothing = false;
  uint32_t cascade_draws = 0;       // their draws, all cascades, as recorded
  uint64_t cascade_vertices = 0;    // observed: vertex shader invocations of the cascades' draws
  // The device counted shader invocations (pipeline statistics queries): the observed counts
  // above are what it did. false: they stay 0.
  bool observed = false;
  uint64_t pixels_shaded = 0;      // sum of lit pixels over local lights
  bool sun_stencil = false;        // the sun pre-pass ran
  uint64_t sun_marked_pixels = 0;  // pixels it marked (shaded by the sun; multisampled, samples / msaa_samples)
  uint32_t decals = 0;           // decal volumes drawn
  uint32_t decal_draws = 0;      // instanced draws they took (runs sharing a blend constant)
  uint32_t weapon_draws = 0;     // view-model parts drawn (also counted in draws)
  uint32_t weapon_lights = 0;    // local lights shaded a second time in the weapon's depth range
  uint32_t transparent_draws = 0;  // the forward transparent pass's draws (not counted in draws)
  uint32_t particle_draws = 0;     // the particle pass's draws, one per batch (not counted in draws)
  uint32_t particle_quads = 0;     // particles it drew
  uint32_t particle_scale = 0;     // their target's size divisor: 1 full, 2 half, 4 quarter (0: none drawn)
  uint32_t msaa_samples = 1;  // RendererDesc::samples
  // Multisampled: the pixels the edge pass marked (their samples differ: shaded per sample, the
  // rest once), and their share of the frame's pixels.
  uint64_t msaa_edge_pixels = 0;
  double msaa_edge_share = 0.0;
  // Multisampled: how the lighting shaded the samples (msaa_lighting_name: "edges", "talk",
  // "every_sample"); empty at one sample.
  std::string msaa_lighting;
  uint32_t draws = 0;
  uint32_t skinned_draws = 0;  // of the geometry pass's draws, those reading skinned vertices
  uint64_t triangles = 0;
  double cpu_record_ms = 0.0;
  double frame_ms = 0.0;  // submit to fence signalled, wall clock

  // The pass named `name` ("geometry", "lighting", ...), or nullptr: a renderer lists every
  // pass it has, recorded or not.
  const PassStats* pass(std::string_view name) const {
    for (const PassStats& p : passes)
      if (name == p.name) return &p;
    return nullptr;
  }
};

// The reference mode's reversed Z applied to a projection: clip depth z' = w - z (near 1, far
// 0). Its own inverse: applied twice it gives `proj` back.
glm::mat4 reversed_z_projection(const glm::mat4& proj);

// Vulkan perspective projection: right-handed view space, depth 0..1, Y flipped.
glm::mat4 perspective(float yfov, float aspect, float znear, float zfar);

// A View for a camera placed by its world matrix (looking down its local -Z); its weapon
// projection has the same field of view and kWeaponNear..kWeaponFar.
View make_view(const glm::mat4& camera_world, float yfov, float aspect, float znear, float zfar);

// A View that frames the box [min, max] from direction `from` (pointing from the box's centre
// towards the camera), with near/far planes fitted around it.
View frame_bounds(const glm::vec3& min, const glm::vec3& max, const glm::vec3& from, float yfov, float aspect);

}  // namespace halogen::render
