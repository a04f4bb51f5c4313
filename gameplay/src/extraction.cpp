// See extraction.h.
#include "halogen/gameplay/extraction.h"

#include <stdexcept>
#include <string>

#include "halogen/ecs/view.h"
#include "halogen/gameplay/components.h"
#include "halogen/render/culling.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {
namespace {

void check(jobs::JobStatus status, const char* step) {
  if (!status.ok()) throw std::runtime_error(std::string("extraction ") + step + " failed: " + status.message);
}

}  // namespace

void FrameExtractor::extract(jobs::JobScheduler& scheduler, const ecs::Registry& registry,
                             std::span<const render::DrawTree> trees, const CameraView& camera,
                             render::FrameDescription& frame, ExtractionStats& stats) {
  stats = ExtractionStats{};
  frame.view = render::make_view(camera.world, camera.yfov, camera.aspect, camera.znear, camera.zfar);
  if (camera.has_prev) frame.view.prev_view_proj = camera.prev_view_proj;
  const glm::mat4 view_proj = frame.view.proj * frame.view.view;
  const render::Frustum frustum = render::frustum_from(view_proj);
  render::DrawContext draw_ctx;
  draw_ctx.eye = glm::vec3(camera.world[3]);
  draw_ctx.proj_scale_y = std::abs(frame.view.proj[1][1]);
  draw_ctx.pass = render::kDrawPassMain;

  // 1. gather
  objects_.clear();
  registry.view<const WorldTransform, const MeshRenderer>().each(
      [&](const WorldTransform& w, const MeshRenderer& m) { objects_.push_back({&w.world, &w.prev_world, m.draw_tree}); });
  for (const Object& o : objects_)
    if (o.tree >= trees.size())
      throw std::out_of_range("MeshRenderer names draw tree " + std::to_string(o.tree) + " of " +
                              std::to_string(trees.size()));
  lights_.clear();
  registry.view<const WorldTransform, const LightComponent>().each([&](const WorldTransform& w, const LightComponent& l) {
    if (!l.enabled) return;
    render::LocalLight light = l.light;
    light.position = glm::vec3(w.world[3]);
    light.direction = -glm::vec3(w.world[2]);
    lights_.push_back(light);
  });
  frame.suns.clear();
  registry.view<const SunComponent>().each([&](const SunComponent& s) {
    if (s.enabled) frame.suns.push_back(s.sun);
  });

  // 2. cull (objects and lights in one parallel_for each)
  const std::size_t n = objects_.size();
  object_spheres_.resize(n);
  object_visible_.resize(n);
  check(jobs::parallel_for(scheduler, 0, n, grain_,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t i = a; i < b; ++i) {
                               const render::DrawTree& t = trees[objects_[i].tree];
                               object_spheres_[i] = render::bounding_sphere(t.bounds_min, t.bounds_max, *objects_[i].world);
                             }
                             render::cull_spheres(std::span(object_spheres_).subspan(a, b - a), frustum,
                                                  std::span(object_visible_).subspan(a, b - a));
                           }),
        "object culling");
  light_spheres_.resize(lights_.size());
  light_visible_.resize(lights_.size());
  for (std::size_t i = 0; i < lights_.size(); ++i) light_spheres_[i] = glm::vec4(lights_[i].position, lights_[i].radius);
  check(jobs::parallel_for(scheduler, 0, lights_.size(), grain_,
                           [&](std::size_t a, std::size_t b) {
                             render::cull_spheres(std::span(light_spheres_).subspan(a, b - a), frustum,
                                                  std::span(light_visible_).subspan(a, b - a));
                           }),
        "light culling");

  // 3. build the display list, one chunk per job, concatenated in chunk order
  const std::size_t chunks = jobs::chunk_count(0, n, grain_);
  if (chunk_parts_.size() < chunks) chunk_parts_.resize(chunks);
  check(jobs::parallel_for(scheduler, 0, n, grain_,
                           [&](std::size_t a, std::size_t b) {
                             std::vector<render::DrawPart>& out = chunk_parts_[a / grain_];
                             out.clear();
                             for (std::size_t i = a; i < b; ++i)
                               if (object_visible_[i])
                                 render::evaluate_draw_tree(trees[objects_[i].tree], *objects_[i].world,
                                                            *objects_[i].prev_world, draw_ctx, out);
                           }),
        "display list");
  frame.opaque.clear();
  for (std::size_t c = 0; c < chunks; ++c) frame.opaque.insert(frame.opaque.end(), chunk_parts_[c].begin(), chunk_parts_[c].end());
  frame.lights.clear();
  for (std::size_t i = 0; i < lights_.size(); ++i)
    if (light_visible_[i]) frame.lights.push_back(lights_[i]);

  stats.objects = static_cast<uint32_t>(n);
  for (uint8_t v : object_visible_) stats.objects_culled += v ? 0 : 1;
  stats.draw_parts = static_cast<uint32_t>(frame.opaque.size());
  stats.lights = static_cast<uint32_t>(lights_.size());
  stats.lights_culled = static_cast<uint32_t>(lights_.size() - frame.lights.size());
  stats.suns = static_cast<uint32_t>(frame.suns.size());
}

}  // namespace halogen::gameplay
