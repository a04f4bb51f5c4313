// Scene description files: JSON that places glTF models, generated boxes, lights, suns and the
// camera (format in docs/SCENES.md). load_scene_file() merges every model into one SceneAsset
// so the scene uploads as one GpuScene (the Vulkan backend); frame_for_scene() turns it into a FrameDescription.
#pragma once

#include <string>
#include <vector>

#include "halogen/render/frame.h"
#include "halogen/render/model_cache.h"
#include "halogen/render/scene_asset.h"

namespace halogen::render {

struct SceneCamera {
  glm::vec3 position{0.0f, 1.0f, 5.0f};
  glm::vec3 target{0.0f};
  float yfov = 0.8f;  // radians
  float znear = 0.05f;
  float zfar = 200.0f;
};

// One entry of the file's models, boxes or lights (a repeated entry gives one per copy), or one
// node of its "gltf_level" (render/gltf_level.h): its name, its "extras" (JSON text, for the
// layers above the renderer), and what it became: instances [first, first + count) of the
// asset, lights [first, first + count), or (Kind::node, a glTF node with no mesh and no local
// light) nothing but a place in the hierarchy.
struct SceneObject {
  enum class Kind { model, box, light, node };
  Kind kind = Kind::box;
  std::string name;
  std::string extras;
  uint32_t first = 0;
  uint32_t count = 0;
  // glTF level nodes: the object this one hangs under (index into LoadedScene::objects, always
  // below this one's; -1: none), where it stands in the world (Kind::node's placement), and where
  // it came from for messages ("glTF 'x.gltf' node 3"); "" for the file's own entries.
  int32_t parent = -1;
  glm::mat4 world{1.0f};
  std::string origin;
};

struct LoadedScene {
  std::string source;
  SceneAsset asset;  // every model and box, merged
  SceneCamera camera;
  std::vector<LocalLight> lights;
  std::vector<DirectionalLight> suns;
  glm::vec3 ambient{0.03f};
  glm::vec3 background{0.0f};
  Sky sky;  // enabled when the file has a "sky" object
  PostProcess post;  // the file's "post" (all off without one)
  std::vector<SceneObject> objects;  // in file order, then the "gltf_level" nodes (parents first)
  std::string gltf_level;            // the "gltf_level" file, as resolved ("" when none)
  std::string gltf_level_extras;     // its default scene's "extras" (JSON text, "" when none): level-wide keys
};

// A file's "gltf_level" (a path, or {"file", "lux_per_unit", "cutoff_lux"}) appends that glTF's
// node hierarchy (render/gltf_level.h) after the file's own entries.
// Throws render::Error naming the file and the JSON path of the problem (e.g.
// "scene 'x.json': lights[2].radius: expected a finite number > 0").
// `gltf` applies to every model; a model entry's "lenient": true loads that model leniently.
// With a `cache`, each model comes from it (loaded once while its files are unchanged).
LoadedScene load_scene_file(const std::string& path, const GltfOptions& gltf = {}, ModelCache* cache = nullptr);

// Appends `src` to `dst` with every instance placed by `transform` (materials, textures and
// meshes re-indexed).
void append_asset(SceneAsset& dst, const SceneAsset& src, const glm::mat4& transform);

FrameDescription frame_for_scene(const LoadedScene& scene, float aspect);

}  // namespace halogen::render
