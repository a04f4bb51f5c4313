// See animation_system.h.
#include "halogen/gameplay/animation_system.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "halogen/ecs/system_context.h"
#include "halogen/spu_jobs/parallel_for.h"

namespace halogen::gameplay {
namespace {

void check(jobs::JobStatus status, jobs::Counter& counter, const char* step) {
  if (!status.ok())
    throw std::runtime_error(std::string("animation ") + step + " failed: " +
                             (counter.failed() ? counter.error_message() : status.message));
}

}  // namespace

AnimationSystem::AnimationSystem(std::span<const SkinnedModel> models, AnimationSettings settings)
    : models_(models), settings_(settings) {
  if (settings_.vertex_grain == 0) settings_.vertex_grain = 1;
  if (settings_.entity_grain == 0) settings_.entity_grain = 1;
}

void AnimationSystem::update(jobs::JobScheduler& scheduler, ecs::Registry& registry, float dt) {
  run(scheduler, registry, dt);
}

void AnimationSystem::add_to(ecs::Scheduler& systems, jobs::JobScheduler& scheduler, const SimulationTime& time) {
  systems.add_system("animate_skinned_meshes", ecs::Access().write<Animator>().write<SkinnedMesh>(),
                     [this, &scheduler, &time](ecs::SystemContext& ctx) { run(scheduler, ctx, time.dt); });
}

template <class World>
void AnimationSystem::run(jobs::JobScheduler& scheduler, World& world, float dt) {
  stats_ = AnimationStats{};
  // 1. gather: outputs sized (allocates only when a mesh is new or changes model), clocks advanced
  entries_.clear();
  std::size_t poses = 0;
  world.template view<SkinnedMesh>().each([&](ecs::Entity e, SkinnedMesh& mesh) {
    if (mesh.model >= models_.size())
      throw std::out_of_range("SkinnedMesh names model " + std::to_string(mesh.model) + " of " +
                              std::to_string(models_.size()));
    const SkinnedModel& model = models_[mesh.model];
    Animator* animator = world.template try_write<Animator>(e);
    if (animator) {
      const std::size_t clips = model.asset->animations.size();
      if (animator->clip >= clips)
        throw std::out_of_range("Animator names clip " + std::to_string(animator->clip) + " of " +
                                std::to_string(clips) + " (" + model.asset->source + ")");
      const float duration = model.asset->animations[animator->clip].duration;
      if (animator->playing && std::isfinite(dt))
        animator->time = clip_time(animator->time + double(dt) * animator->speed, double(duration), animator->loop);
    }
    const std::size_t n = model.rest.size();
    const bool had_prev = mesh.skinned_frames > 0 && mesh.vertices.size() == n && mesh.prev_positions.size() == n &&
                          mesh.first_primitive == model.first_primitive;
    if (!had_prev) mesh.skinned_frames = 0;
    mesh.vertices.resize(n);
    mesh.prev_positions.resize(n);
    mesh.palette.resize(model.joint_count);
    mesh.first_primitive = model.first_primitive;
    if (mesh.primitive_vertex_offsets != model.primitive_vertex_offsets)
      mesh.primitive_vertex_offsets = model.primitive_vertex_offsets;
    entries_.push_back({animator, &mesh, &model, poses, had_prev});
    poses += model.asset->nodes.size();
  });
  poses_.resize(poses);
  worlds_.resize(poses);

  // 2. pose: clip -> local transforms -> node world matrices -> the skin's palette
  jobs::Counter counter;
  check(jobs::parallel_for(scheduler, counter, 0, entries_.size(), settings_.entity_grain,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t i = a; i < b; ++i) {
                               const Entry& e = entries_[i];
                               const render::SceneAsset& asset = *e.model->asset;
                               const std::span<JointPose> pose(poses_.data() + e.pose_first, asset.nodes.size());
                               const std::span<glm::mat4> world(worlds_.data() + e.pose_first, asset.nodes.size());
                               rest_pose(asset.nodes, pose);
                               if (e.animator) sample_clip(asset.animations[e.animator->clip], float(e.animator->time), pose);
                               world_matrices(asset.nodes, pose, world);
                               skinning_matrices(asset.skins[e.model->skin], world, e.mesh->palette);
                             }
                           }),
        counter, "pose");

  // 3. skin: grain-sized vertex ranges of every entity
  ranges_.clear();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto n = static_cast<uint32_t>(entries_[i].model->rest.size());
    for (uint32_t first = 0; first < n; first += static_cast<uint32_t>(settings_.vertex_grain))
      ranges_.push_back({static_cast<uint32_t>(i), first,
                         static_cast<uint32_t>(std::min<std::size_t>(n, first + settings_.vertex_grain)), {}});
    stats_.vertices += n;
  }
  counter.reset();
  check(jobs::parallel_for(scheduler, counter, 0, ranges_.size(), 1,
                           [&](std::size_t a, std::size_t b) {
                             for (std::size_t r = a; r < b; ++r) {
                               Range& range = ranges_[r];
                               const Entry& e = entries_[range.entry];
                               const std::size_t first = range.first, count = range.last - range.first;
                               std::vector<render::Vertex>& out = e.mesh->vertices;
                               glm::vec3* prev = e.mesh->prev_positions.data() + first;
                               if (e.had_prev)
                                 for (std::size_t i = 0; i < count; ++i) prev[i] = out[first + i].position;
                               range.bounds = skin_vertices(std::span(e.model->rest).subspan(first, count),
                                                            std::span(e.model->influences).subspan(first, count),
                                                            e.mesh->palette, std::span(out).subspan(first, count));
                               if (!e.had_prev)  // first frame: no motion from the animation
                                 for (std::size_t i = 0; i < count; ++i) prev[i] = out[first + i].position;
                             }
                           }),
        counter, "skinning");

  // 4. bounds, per entity, in range order
  for (const Entry& e : entries_) e.mesh->bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (const Range& range : ranges_) {
    render::Bounds& b = entries_[range.entry].mesh->bounds;
    b.min = glm::min(b.min, range.bounds.min);
    b.max = glm::max(b.max, range.bounds.max);
  }
  for (const Entry& e : entries_) e.mesh->skinned_frames += 1;
  stats_.entities = static_cast<uint32_t>(entries_.size());
  stats_.skin_jobs = static_cast<uint32_t>(ranges_.size());
}

}  // namespace halogen::gameplay
