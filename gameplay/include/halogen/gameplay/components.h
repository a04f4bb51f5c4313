// The render components of Halogen's ECS (mesh, light, sun, sky, camera) and the transforms they
// hang on. Plain structs: gameplay systems and scripts write them, the extraction jobs
// (extraction.h) read them to build the renderer's FrameDescription.
#pragma once

#include <cstdint>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "halogen/render/frame.h"

namespace halogen::gameplay {

// Where an entity is, as authored (no hierarchy yet: local = world).
struct Transform {
  glm::vec3 position{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

// The matrices the renderer needs, derived from Transform by update_world_transforms():
// this frame's and last frame's (for motion vectors).
struct WorldTransform {
  glm::mat4 world{1.0f};
  glm::mat4 prev_world{1.0f};
  uint32_t moved_tick = 0;  // registry tick of the last Transform change
};

// A drawable object: its decision tree of DrawParts, by index into the level's tree library.
struct MeshRenderer {
  uint32_t draw_tree = 0;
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

struct CameraComponent {
  float yfov = 1.0f;  // radians
  float znear = 0.05f;
  float zfar = 200.0f;
};

glm::mat4 to_matrix(const Transform& t);

}  // namespace halogen::gameplay
