// See level.h.
#include "halogen/sandbox/level.h"

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "halogen/gameplay/components.h"
#include "halogen/gameplay/transform_system.h"

namespace halogen::sandbox {

Level make_level(const render::LoadedScene& scene, float aspect) {
  Level level;
  level.asset = scene.asset;
  for (uint32_t m = 0; m < level.asset.meshes.size(); ++m) level.trees.push_back(render::single_mesh_tree(level.asset, m));
  ecs::Registry& r = *level.registry;
  for (const render::InstanceAsset& inst : scene.asset.instances) {
    gameplay::Transform t;
    glm::vec3 skew;
    glm::vec4 perspective;
    glm::decompose(inst.world, t.scale, t.rotation, t.position, skew, perspective);
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, t);
    r.emplace<gameplay::WorldTransform>(e);
    r.emplace<gameplay::MeshRenderer>(e, gameplay::MeshRenderer{inst.mesh});
  }
  for (const render::LocalLight& light : scene.lights) {
    gameplay::Transform t;
    t.position = light.position;
    // A spot shines along its transform's -Z.
    const glm::vec3 dir = glm::length(light.direction) > 1e-6f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    t.rotation = glm::quat_cast(glm::inverse(glm::lookAt(glm::vec3(0.0f), dir, up)));
    const ecs::Entity e = r.create();
    r.emplace<gameplay::Transform>(e, t);
    r.emplace<gameplay::WorldTransform>(e);
    r.emplace<gameplay::LightComponent>(e, gameplay::LightComponent{light, true});
  }
  for (const render::DirectionalLight& sun : scene.suns)
    r.emplace<gameplay::SunComponent>(r.create(), gameplay::SunComponent{sun, true});
  if (scene.sky.enabled) r.emplace<gameplay::SkyComponent>(r.create(), gameplay::SkyComponent{scene.sky, true});
  gameplay::update_world_transforms(r);

  const glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
  level.camera.world = glm::inverse(glm::lookAt(scene.camera.position, scene.camera.target,
                                                std::abs(forward.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0)));
  level.camera.yfov = scene.camera.yfov;
  level.camera.aspect = aspect;
  level.camera.znear = scene.camera.znear;
  level.camera.zfar = scene.camera.zfar;
  level.ambient = scene.ambient;
  level.background = scene.background;
  return level;
}

}  // namespace halogen::sandbox
