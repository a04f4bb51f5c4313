// SceneAsset: a glTF scene turned into plain arrays the renderer can upload as they are:
// one vertex array and one 32-bit index array for all meshes, materials reduced to the
// G-buffer's terms, decoded textures, and the node hierarchy flattened into world-space
// instances, cameras and KHR_lights_punctual lights. Skinned meshes add a parallel stream of
// joint influences, their skeletons (joints and their ancestors, parents first) and animation
// clips (docs/animation.md). Produced by load_gltf(); consumed by GpuScene (upload), by the
// skinning jobs (gameplay/skinning.h) and by whoever builds frame descriptions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/ext/vector_uint4_sized.hpp>

#include "halogen/render/host_image.h"

namespace halogen::render {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec4 tangent;  // xyz tangent, w = bitangent sign (glTF convention)
  glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 48);

struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
};

// Up to four joint influences of one skinned vertex (glTF JOINTS_0/WEIGHTS_0, and _1 when
// present: the four largest are kept). Weights are finite, non-negative and sum to 1; unused
// slots have weight 0 and joint 0. A vertex whose weights were all zero is bound to joint 0
// with weight 1 (the loader warns). Joints index SkinAsset::joints.
struct SkinVertex {
  glm::u16vec4 joints{0};
  glm::vec4 weights{1.0f, 0.0f, 0.0f, 0.0f};
};
static_assert(sizeof(SkinVertex) == 24);

// One draw's worth of geometry: a glTF primitive.
struct PrimitiveAsset {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  int32_t vertex_offset = 0;
  uint32_t vertex_count = 0;  // vertices [vertex_offset, vertex_offset + vertex_count) are its own
  uint32_t material = 0;  // index into SceneAsset::materials (a default one is appended if needed)
  // Object space. For a skinned primitive: the bounds of its rest pose as skinned (what the
  // skeleton at rest draws), which is where its vertices land, not the raw bind-space positions.
  Bounds bounds;
  // Skinned primitives: the first of vertex_count SkinVertex in SceneAsset::skin_vertices,
  // parallel to its vertices. -1: not skinned.
  int32_t skin_first = -1;
  // glTF TEXCOORD_1, one per vertex when the primitive has it (else empty): the lightmap UVs
  // the baker uses for the primitive (docs/BAKING.md). Not a vertex attribute the renderer
  // uploads yet.
  std::vector<glm::vec2> uv1;
};

struct MeshAsset {
  std::string name;
  std::vector<PrimitiveAsset> primitives;
};

constexpr int32_t kNoTexture = -1;

// glTF metallic-roughness, kept as authored; the conversion to the G-buffer's albedo,
// specular intensity and specular power happens in the shader (gbuffer_encoding.h documents it).
struct MaterialAsset {
  std::string name;
  glm::vec4 base_color{1.0f};
  glm::vec3 emissive{0.0f};
  float metallic = 1.0f;
  float roughness = 1.0f;
  float normal_scale = 1.0f;
  float occlusion_strength = 1.0f;
  int32_t base_color_texture = kNoTexture;  // index into SceneAsset::textures
  int32_t normal_texture = kNoTexture;
  int32_t metallic_roughness_texture = kNoTexture;
  int32_t occlusion_texture = kNoTexture;
  int32_t emissive_texture = kNoTexture;
  float sun_occlusion = 1.0f;  // pre-baked sun visibility until baking exists (0 = never sunlit)
  bool double_sided = false;
  bool alpha_mask = false;
  // glTF alphaMode BLEND (or a scene box's "opacity" below 1): base colour alpha is coverage;
  // drawn in the forward transparent pass, not into the G-buffer, casting no shadow.
  bool alpha_blend = false;
  float alpha_cutoff = 0.5f;
};

struct TextureAsset {
  std::string name;
  HostImage image;  // RGBA8
  bool srgb = false;  // base colour and emissive are sRGB; normal and metal-rough are linear
};

struct InstanceAsset {
  uint32_t mesh = 0;
  glm::mat4 world{1.0f};  // skinned instances: identity (glTF ignores a skinned mesh node's transform)
  int32_t skin = -1;      // index into SceneAsset::skins, -1: rigid
};

// A node of a skeleton: a joint or an ancestor of one, with its rest local transform. Skinned
// vertices land in the space of the glTF scene's roots (the skeleton's ancestors included).
struct NodeAsset {
  std::string name;
  int32_t parent = -1;  // index into SceneAsset::nodes, always below this node's own index
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  int32_t gltf_node = -1;  // the glTF node it came from (for messages)
};

// A glTF skin: joint matrix j = world(nodes[joints[j]]) * inverse_bind[j].
struct SkinAsset {
  std::string name;
  std::vector<uint32_t> joints;         // indices into SceneAsset::nodes
  std::vector<glm::mat4> inverse_bind;  // one per joint
};

enum class AnimationPath : uint8_t { translation, rotation, scale };
enum class Interpolation : uint8_t { linear, step, cubic_spline };

// Keyframes of one animated property. times: finite, strictly increasing, at least one.
// values: translation/scale in xyz, rotation as a unit quaternion (x, y, z, w); one per key,
// or three per key for cubic_spline (in-tangent, value, out-tangent), as glTF stores them.
struct AnimationSampler {
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;
  std::vector<glm::vec4> values;
};

struct AnimationChannel {
  uint32_t node = 0;  // index into SceneAsset::nodes
  AnimationPath path = AnimationPath::rotation;
  uint32_t sampler = 0;  // index into AnimationAsset::samplers
};

struct AnimationAsset {
  std::string name;
  std::vector<AnimationSampler> samplers;
  std::vector<AnimationChannel> channels;
  float duration = 0.0f;  // the last key time over all samplers (clips start at 0)
};

struct CameraAsset {
  std::string name;
  glm::mat4 world{1.0f};
  float yfov = 0.8f;
  float znear = 0.1f;
  float zfar = 100.0f;  // glTF allows infinite; the loader substitutes 1000 * znear
};

enum class LightType : uint8_t { directional, point, spot };

struct LightAsset {
  std::string name;
  LightType type = LightType::point;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  float range = 0.0f;  // 0: unlimited in glTF; the renderer derives a cutoff
  float inner_cone = 0.0f;
  float outer_cone = 0.785398f;
  glm::mat4 world{1.0f};  // light points down its local -Z
};

// A node of the glTF's default scene as load_gltf() placed it (parents before children): the
// node hierarchy that a level built from one glTF keeps as its transform hierarchy
// (render/gltf_level.h, docs/LEVELS.md "A level from one glTF"). append_asset() does not carry
// these: they describe the file as loaded, not a merged asset.
struct SceneNodeAsset {
  std::string name;        // the node's name ("" when it has none)
  int32_t parent = -1;     // index into SceneAsset::scene_nodes, always below this node's own
  int32_t gltf_node = -1;  // the glTF node it came from (for messages)
  glm::mat4 local{1.0f};   // relative to the parent
  glm::mat4 world{1.0f};
  int32_t instance = -1;   // the mesh instance it placed (into SceneAsset::instances), -1: none
  int32_t light = -1;      // its KHR_lights_punctual light (into SceneAsset::lights), -1: none
  std::string extras;      // its "extras" as JSON text, "" when it has none
};

struct SceneAsset {
  std::string source;  // the file it came from
  std::vector<std::string> files_read;  // the model file, then each external buffer and image it read
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::vector<MeshAsset> meshes;
  std::vector<MaterialAsset> materials;
  std::vector<TextureAsset> textures;
  std::vector<InstanceAsset> instances;
  std::vector<CameraAsset> cameras;
  std::vector<LightAsset> lights;
  std::vector<SkinVertex> skin_vertices;  // skinned primitives' influences (PrimitiveAsset::skin_first)
  std::vector<NodeAsset> nodes;           // the skeletons' nodes, parents before children
  std::vector<SkinAsset> skins;
  std::vector<AnimationAsset> animations;
  std::vector<SceneNodeAsset> scene_nodes;  // the default scene's nodes as placed
  std::string scene_extras;  // the default scene's own "extras" as JSON text ("" when none): a glTF level's level-wide keys
  std::vector<std::string> warnings;  // recoverable problems, each naming the file

  // World-space bounds of all instances.
  Bounds world_bounds() const;
};

// Loads a .gltf or .glb. Unrecoverable problems (missing file, broken JSON or GLB container,
// missing buffers, a URI outside the model's folder) throw render::Error naming the file; so,
// in strict mode (the default), does every structural error of the document (references,
// offsets, bounds, a node graph that is not a forest, versions, required extensions: see
// gltf_validate.h) and an out-of-range accessor of a primitive. Recoverable ones (missing or
// undecodable textures, in lenient mode out-of-range accessors in one primitive, non-finite
// positions, missing normals/tangents, no materials) are fixed with a documented fallback and
// recorded in `warnings` (also logged).
// Skins and animations never make a file fail: broken skin data (joint or node indices out of
// range, mismatched counts, non-finite matrices or weights) and broken animation data
// (non-increasing or non-finite times, mismatched key counts, NaN values, unknown targets) are
// dropped or repaired with a warning naming the file and the problem (docs/animation.md lists
// each fallback).
struct GltfOptions {
  // false (strict, the default): a file with what the Khronos glTF-Validator calls an error is
  // refused with one line naming the file, the JSON pointer and the problem (docs/SECURITY.md).
  // true: what can be loaded is, with a warning per dropped or repaired part.
  bool lenient = false;
};
SceneAsset load_gltf(const std::string& path, const GltfOptions& options = {});

// translate(t) * rotate(r) * scale(s): a node's local matrix from its TRS, as glTF composes it.
glm::mat4 trs_matrix(const glm::vec3& translation, const glm::quat& rotation, const glm::vec3& scale);

}  // namespace halogen::render
