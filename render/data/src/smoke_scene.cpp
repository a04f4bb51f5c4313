// See smoke_scene.h.
#include "halogen/render/smoke_scene.h"

#include <cstdlib>

#include "halogen/render/draw_tree.h"
#include "halogen/render/transparent.h"

#ifndef HALOGEN_DEFAULT_ASSET_DIR
#error "render/data/CMakeLists.txt defines HALOGEN_DEFAULT_ASSET_DIR"
#endif

namespace halogen::render {

std::string asset_path(const std::string& relative) {
  const char* dir = std::getenv("HALOGEN_ASSET_DIR");
  return std::string(dir && *dir ? dir : HALOGEN_DEFAULT_ASSET_DIR) + "/" + relative;
}

namespace {

constexpr float kSmokeFov = 0.7f;
const glm::vec3 kSmokeViewDirection(0.35f, 0.15f, 1.0f);

DirectionalLight smoke_sun() {
  DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.6f, -0.7f));
  sun.color = glm::vec3(1.0f, 0.96f, 0.9f);
  sun.intensity = 1.6f;
  return sun;
}
const glm::vec3 kSmokeAmbient(0.12f, 0.13f, 0.16f);
const glm::vec3 kSmokeBackground(0.18f, 0.2f, 0.24f);

}  // namespace

FrameDescription smoke_frame(const SceneAsset& asset, float aspect) {
  FrameDescription frame;
  const Bounds b = asset.world_bounds();
  frame.view = frame_bounds(b.min, b.max, kSmokeViewDirection, kSmokeFov, aspect);
  append_asset_draws(asset, glm::mat4(1.0f), frame.opaque);
  frame.suns.push_back(smoke_sun());
  frame.ambient = kSmokeAmbient;
  frame.background = kSmokeBackground;
  move_transparents(frame, asset);
  return frame;
}

LoadedScene smoke_scene(SceneAsset asset, float aspect) {
  LoadedScene scene;
  const Bounds b = asset.world_bounds();
  const View v = frame_bounds(b.min, b.max, kSmokeViewDirection, kSmokeFov, aspect);
  const glm::mat4 camera_world = glm::inverse(v.view);
  scene.camera.position = glm::vec3(camera_world[3]);
  scene.camera.target = scene.camera.position - glm::vec3(camera_world[2]);
  scene.camera.yfov = kSmokeFov;
  scene.camera.znear = v.znear;
  scene.camera.zfar = v.zfar;
  scene.asset = std::move(asset);
  scene.suns.push_back(smoke_sun());
  scene.ambient = kSmokeAmbient;
  scene.background = kSmokeBackground;
  return scene;
}

}  // namespace halogen::render
