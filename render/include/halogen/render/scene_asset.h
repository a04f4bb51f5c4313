// SceneAsset: a glTF scene turned into plain arrays the renderer can upload as they are:
// one vertex array and one 32-bit index array for all meshes, materials reduced to the
// G-buffer's terms, decoded textures, and the node hierarchy flattened into world-space
// instances, cameras and KHR_lights_punctual lights. Produced by load_gltf(); consumed by
// GpuScene (upload) and by whoever builds frame descriptions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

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

// One draw's worth of geometry: a glTF primitive.
struct PrimitiveAsset {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  int32_t vertex_offset = 0;
  uint32_t material = 0;  // index into SceneAsset::materials (a default one is appended if needed)
  Bounds bounds;          // object space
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
  float alpha_cutoff = 0.5f;
};

struct TextureAsset {
  std::string name;
  HostImage image;  // RGBA8
  bool srgb = false;  // base colour and emissive are sRGB; normal and metal-rough are linear
};

struct InstanceAsset {
  uint32_t mesh = 0;
  glm::mat4 world{1.0f};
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

struct SceneAsset {
  std::string source;  // the file it came from
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::vector<MeshAsset> meshes;
  std::vector<MaterialAsset> materials;
  std::vector<TextureAsset> textures;
  std::vector<InstanceAsset> instances;
  std::vector<CameraAsset> cameras;
  std::vector<LightAsset> lights;
  std::vector<std::string> warnings;  // recoverable problems, each naming the file

  // World-space bounds of all instances.
  Bounds world_bounds() const;
};

// Loads a .gltf or .glb. Unrecoverable problems (missing file, broken JSON, missing buffers)
// throw render::Error naming the file. Recoverable ones (missing or undecodable textures,
// out-of-range accessors in one primitive, non-finite positions, missing normals/tangents,
// no materials) are fixed with a documented fallback and recorded in `warnings` (also logged).
SceneAsset load_gltf(const std::string& path);

}  // namespace halogen::render
