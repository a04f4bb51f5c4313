// See smoke.h.
#include "halogen/sandbox/smoke.h"

#include <cstdlib>

#ifndef HALOGEN_DEFAULT_ASSET_DIR
#error "sandbox/CMakeLists.txt defines HALOGEN_DEFAULT_ASSET_DIR"
#endif

namespace halogen::sandbox {

std::string asset_path(const std::string& relative) {
  const char* dir = std::getenv("HALOGEN_ASSET_DIR");
  return std::string(dir && *dir ? dir : HALOGEN_DEFAULT_ASSET_DIR) + "/" + relative;
}

render::FrameDescription smoke_frame(const render::SceneAsset& asset, const render::GpuScene& scene, float aspect) {
  render::FrameDescription frame;
  const render::Bounds b = asset.world_bounds();
  frame.view = render::frame_bounds(b.min, b.max, glm::vec3(0.35f, 0.15f, 1.0f), 0.7f, aspect);
  scene.append_draws(asset, glm::mat4(1.0f), frame.opaque);
  render::DirectionalLight sun;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.6f, -0.7f));
  sun.color = glm::vec3(1.0f, 0.96f, 0.9f);
  sun.intensity = 1.6f;
  frame.suns.push_back(sun);
  frame.ambient = glm::vec3(0.12f, 0.13f, 0.16f);
  frame.background = glm::vec3(0.18f, 0.2f, 0.24f);
  return frame;
}

}  // namespace halogen::sandbox
