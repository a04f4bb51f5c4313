// Level: a scene description (render/scene_description.h) brought into the ECS: one entity per
// mesh instance (Transform + WorldTransform + MeshRenderer), per light and per sun, plus the
// DrawTree library and the camera. The sandbox's frame loop runs the ECS systems and the
// extraction jobs over it; the renderer only ever sees the FrameDescription they build.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/extraction.h"
#include "halogen/render/draw_tree.h"
#include "halogen/render/scene_description.h"

namespace halogen::sandbox {

struct Level {
  render::SceneAsset asset;               // geometry and materials (instances unused)
  std::vector<render::DrawTree> trees;    // one per mesh
  std::unique_ptr<ecs::Registry> registry = std::make_unique<ecs::Registry>();
  gameplay::CameraView camera;
  glm::vec3 ambient{0.03f};
  glm::vec3 background{0.0f};
};

Level make_level(const render::LoadedScene& scene, float aspect);

}  // namespace halogen::sandbox
