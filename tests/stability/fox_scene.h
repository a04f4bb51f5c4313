// The Fox scene of the stability suite's file-boundary cases (skin_weights_test.cpp,
// non_finite_input_test.cpp): Fox.glb patched in one float attribute, and the Fox mid-walk on a
// floor through the ECS, the animation system and extraction, rendered.
#pragma once

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/gameplay/transform_system.h"
#include "halogen/render/deferred_renderer.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/procedural.h"
#include "halogen/render/smoke_scene.h"

namespace halogen::gameplay::stability {

constexpr uint32_t kFoxW = 320, kFoxH = 180;

// Fox.glb with its first primitive's float accessor `attribute` (WEIGHTS_0: vec4, POSITION:
// vec3) rewritten by `patch(vertex, value)`, written to `out`.
template <class T, class Patch>
std::filesystem::path patched_fox(const std::filesystem::path& out, const char* attribute, const Patch& patch) {
  std::ifstream in(render::asset_path("gltf/Fox/Fox.glb"), std::ios::binary);
  std::vector<char> glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
  const std::size_t bin = 20 + json_length + 8;  // the BIN chunk's data
  const nlohmann::json& accessor = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"][attribute].get<int>()];
  const nlohmann::json& view = doc["bufferViews"][accessor["bufferView"].get<int>()];
  EXPECT_EQ(accessor["componentType"].get<int>(), 5126) << attribute << ": floats expected";
  const std::size_t stride = view.value("byteStride", sizeof(T)), count = accessor["count"].get<std::size_t>();
  const std::size_t first = bin + view["byteOffset"].get<std::size_t>() + accessor.value("byteOffset", std::size_t{0});
  for (std::size_t v = 0; v < count; ++v) {
    T value;
    std::memcpy(&value, glb.data() + first + v * stride, sizeof value);
    value = patch(v, value);
    std::memcpy(glb.data() + first + v * stride, &value, sizeof value);
  }
  std::ofstream(out, std::ios::binary).write(glb.data(), std::streamsize(glb.size()));
  return out;
}

struct Posed {
  render::HostImage image;
  std::vector<render::Vertex> vertices;  // this frame's skinned vertices (object space)
  render::FrameStats stats;
};

// The Fox mid-walk on a floor under a sun, skinned with `model`'s influences (`asset` is the
// model's scene with_floor(), `scene` any upload of the same layout).
inline Posed pose(render::DeferredRenderer& renderer, const render::GpuScene& scene, const render::SceneAsset& asset,
           SkinnedModel model) {
  std::vector<SkinnedModel> models{std::move(model)};
  AnimationSystem animation(models);
  jobs::JobScheduler jobs(jobs::SchedulerConfig{.threads = 2});
  ecs::Registry r;
  std::vector<render::DrawTree> trees{render::single_mesh_tree(asset, 0),
                                      render::single_mesh_tree(asset, uint32_t(asset.meshes.size() - 1))};
  const ecs::Entity floor = r.create();
  r.emplace<Transform>(floor);
  r.emplace<WorldTransform>(floor);
  r.emplace<MeshRenderer>(floor, MeshRenderer{1});
  const ecs::Entity fox = r.create();
  Transform t;
  t.scale = glm::vec3(0.01f);
  r.emplace<Transform>(fox, t);
  r.emplace<WorldTransform>(fox);
  r.emplace<MeshRenderer>(fox, MeshRenderer{0});
  r.emplace<SkinnedMesh>(fox, SkinnedMesh{0});
  Animator a;
  a.clip = 1;     // the walk
  a.time = 0.35;  // mid-stride
  r.emplace<Animator>(fox, a);
  SunComponent sun;
  sun.sun.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.6f));
  sun.sun.intensity = 1.6f;
  r.emplace<SunComponent>(r.create(), sun);
  update_world_transforms(r);
  CameraView camera;
  camera.world = glm::inverse(glm::lookAt(glm::vec3(2.1f, 0.75f, 0.5f), glm::vec3(0.0f, 0.35f, -0.1f), glm::vec3(0, 1, 0)));
  camera.yfov = 0.6f;
  camera.aspect = float(kFoxW) / float(kFoxH);
  camera.zfar = 30.0f;
  FrameExtractor extractor;
  render::FrameDescription frame;
  ExtractionStats stats;
  const jobs::JobStatus s = jobs.run_main([&] {
    animation.update(jobs, r, 0.0f);
    extractor.extract(jobs, r, trees, camera, frame, stats);
  });
  EXPECT_TRUE(s.ok()) << s.message;
  frame.ambient = glm::vec3(0.12f);
  frame.background = glm::vec3(0.3f, 0.4f, 0.5f);
  const render::FrameStats frame_stats = renderer.render(frame, scene);
  return {renderer.read_output(), frame.skinned_vertices, frame_stats};
}

// The asset as loaded, plus a floor (the last mesh).
inline render::SceneAsset with_floor(render::SceneAsset asset) {
  render::MaterialAsset m;
  m.base_color = glm::vec4(0.55f, 0.55f, 0.5f, 1.0f);
  m.metallic = 0.0f;
  render::add_plane(asset, 6.0f, glm::mat4(1.0f), render::add_material(asset, m));
  return asset;
}

}  // namespace halogen::gameplay::stability
