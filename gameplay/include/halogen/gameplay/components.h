// The render components of Halogen's ECS (mesh, skinned mesh and its animator, light, sun, sky,
// camera) and the transforms they hang on. Plain structs: gameplay systems and scripts write them, the extraction jobs
// (extraction.h) read them to build the renderer's FrameDescription.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "halogen/ecs/entity.h"
#include "halogen/render/frame.h"

namespace halogen::gameplay {

// The script bindings and the level reader's extras (decals, paths) refuse positions farther
// than this on any axis: 1e9 m still has 0.1 micrometre steps in double.
constexpr double kMaxWorldCoordinate = 1e9;

// Where an entity is, as authored: relative to its Parent's world transform when it has one,
// else the world's (docs/gameplay.md "Transform hierarchy"). The position is a double:
// a float holds a metre to 0.06 mm at 1 km but only to 6 cm at 1000 km from the origin, and the
// renderer draws everything relative to the camera (docs/STABILITY.md "Far from the origin").
struct Transform {
  glm::dvec3 position{0.0};  // metres, at most kMaxWorldCoordinate from the origin on every axis
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

// The transform hierarchy: the entity's Transform is relative to `entity`'s world transform.
// update_world_transforms composes parent.world x local in double, parents before children, so
// whatever follows something (the held weapon the eye, an emitter a moving platform) moves with
// it in the same tick. A parent that does not exist (destroyed) leaves its children as roots:
// their Transform is then their world transform. Cycles are refused where links are made
// (the level file, scripts: would_cycle) and, met anyway, cut at the link that closes them.
struct Parent {
  ecs::Entity entity = ecs::null_entity;
};

// Whether making `parent` the parent of `child` would close a loop (child is parent, or one of
// its ancestors).
template <class World>
bool would_cycle(const World& world, ecs::Entity child, ecs::Entity parent) {
  for (int depth = 0; depth < 256 && !ecs::is_null(parent); ++depth) {
    if (parent == child) return true;
    const Parent* up = world.template try_get<Parent>(parent);
    if (up == nullptr) return false;
    parent = up->entity;
  }
  return true;  // deeper than any hierarchy is: treat as a loop
}

// The matrices the renderer needs, derived from Transform by update_world_transforms():
// this frame's and last frame's (for motion vectors). Double, like the position: extraction
// subtracts the camera's position from them before they become the renderer's float matrices.
struct WorldTransform {
  glm::dmat4 world{1.0};
  glm::dmat4 prev_world{1.0};
  uint32_t moved_tick = 0;  // registry tick of the last Transform change
};

// A drawable object: its decision tree of DrawParts, by index into the level's tree library.
struct MeshRenderer {
  uint32_t draw_tree = 0;
  // false: decals never land on it (a moving object). Skinned objects, path followers and
  // anything that moved during the last tick never receive them either.
  bool receives_decals = true;
  // Its parts draw the level's baked lightmaps (static geometry): an index into the extractor's
  // lightmap bindings (FrameExtractor::set_lightmaps). kNoLightmaps: when the level has probes,
  // the extraction's IBL job lights it from them instead of the ambient term.
  static constexpr int32_t kNoLightmaps = -1;
  int32_t lightmaps = kNoLightmaps;
};

// Render component "weapon view-model": an entity with this, a MeshRenderer and a
// WorldTransform is drawn by the weapon pass with its own projection into the first 5 % of
// the depth range (never culled, never a shadow caster, never a decal receiver). The first
// one found sets the frame's weapon projection.
struct WeaponViewModel {
  float yfov = 0.0f;  // radians; 0: the camera's
  float znear = render::kWeaponNear;
  float zfar = render::kWeaponFar;
};

// Plays one clip of a skinned entity's model (AnimationSystem, animation_system.h). `time`
// advances by the simulation's dt * speed each frame (never a wall clock) and is kept wrapped
// into the clip when looping, clamped to it otherwise.
struct Animator {
  uint32_t clip = 0;  // index into the model's SceneAsset::animations
  // Seconds into the clip. Double: the clock adds a tick and wraps every tick, and in float it
  // drifted 35 ms from the exact clip time over 24 hours of ticks (docs/STABILITY.md "Time").
  double time = 0.0;
  float speed = 1.0f;
  bool loop = true;
  bool playing = true;
};

// A skinned mesh drawn with a MeshRenderer: `model` indexes the level's SkinnedModel library.
// The rest is written by AnimationSystem every frame and read by extraction: this frame's
// skinned vertices (object space: the entity's WorldTransform places them), last frame's
// positions (motion vectors), their bounds (culling) and which primitives they hold.
struct SkinnedMesh {
  uint32_t model = 0;
  // --- output of the animation system ---
  std::vector<render::Vertex> vertices;
  std::vector<glm::vec3> prev_positions;    // same size as vertices once the first frame ran
  render::Bounds bounds;                    // of `vertices`
  uint32_t first_primitive = 0;             // see SkinnedModel
  std::vector<uint32_t> primitive_vertex_offsets;
  std::vector<glm::mat4> palette;           // the skin's joint matrices this frame
  uint32_t skinned_frames = 0;              // frames skinned so far (0: nothing to draw yet)
};

// A point or spot light. Its position and direction come from the entity's transform (a spot
// shines along the transform's local -Z); `light.position` and `light.direction` are ignored.
struct LightComponent {
  render::LocalLight light;
  bool enabled = true;
};

struct SunComponent {
  render::DirectionalLight sun;
  bool enabled = true;
};

// The level's background (the first enabled one is drawn).
struct SkyComponent {
  render::Sky sky;
  bool enabled = true;
};

// The level's post-processing (render/post.h: exposure, tone curve, bloom, colour correction,
// grain): the first enabled one is the frame's. Extraction copies it and bakes its LUTs.
struct PostProcessComponent {
  render::PostProcess post;
  bool enabled = true;
};

// What scripts and level files find entities by (need not be unique: find returns the first).
struct NameComponent {
  std::string name;
};

// A decal request, rendered into the G-buffer by the decal pass (issue 7): a box projected
// along -normal, centred on the entity's Transform position, `size` wide and high and
// `depth` deep. `material` indexes the level's decal materials. The simulation counts `age`
// up each tick and destroys the entity when it reaches `lifetime` (0: lives forever).
struct DecalComponent {
  glm::vec3 normal{0.0f, 1.0f, 0.0f};
  glm::vec2 size{0.5f};
  float depth = 0.1f;
  uint32_t material = 0;
  float lifetime = 0.0f;
  float age = 0.0f;
};

// Render component "light probe" (issue 21): a point where the static light was baked as
// spherical harmonics, bands 0 to 2 (render/sh.h: 9 RGB coefficients of radiance, in the order
// Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22). The sandbox's level loader makes one per
// probe position of the level and fills `sh` from `<level>.probes.json` when its content hash
// matches the level (docs/BAKING.md "In the sandbox"); `baked` false: no valid bake, the
// coefficients are zero and the level's ambient stands in (the IBL job treats such a probe as
// the ambient term). Objects without lightmaps blend the four nearest within their `radius`
// (extraction's IBL job, render/ibl.h). Scripts read and move them
// (halogen.get_probe / set_probe). The position is a double, as Transform's.
struct ProbeComponent {
  glm::dvec3 position{0.0};
  float radius = 4.0f;  // metres of influence
  std::array<glm::vec3, 9> sh{};
  bool baked = false;
};

struct CameraComponent {
  float yfov = 1.0f;  // radians
  float znear = 0.05f;
  float zfar = 200.0f;
};

// The world matrix of `t`, composed in double.
glm::dmat4 to_matrix(const Transform& t);

// The Transform of an affine matrix (translation, rotation, scale; any shear is lost). The
// double one keeps its translation in double (its rotation and scale become float).
Transform transform_from(const glm::dmat4& m);
Transform transform_from(const glm::mat4& m);

}  // namespace halogen::gameplay
