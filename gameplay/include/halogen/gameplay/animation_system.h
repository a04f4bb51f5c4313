// AnimationSystem: the ECS system that animates and skins every SkinnedMesh, as jobs.
//   1. gather  (serial) entities with a SkinnedMesh, their Animator advanced by dt * speed
//   2. pose    parallel_for over entities: clip sampled (animation.h), node world matrices,
//              the skin's matrix palette
//   3. skin    parallel_for over vertex ranges of every entity (SkinningSettings::vertex_grain
//              vertices per job, like the talk's SPU skinning jobs): last frame's positions kept
//              for motion vectors, skin_vertices() (skinning.h) into SkinnedMesh::vertices,
//              each range's bounds
//   4. bounds  (serial) ranges folded per entity into SkinnedMesh::bounds, which extraction
//              culls with instead of the rest pose's
// Ranges are cut by the grain alone, never by worker count, and each vertex depends only on its
// inputs, so the output is bit-identical for any number of workers. Scratch persists across
// frames. Must run inside a job (JobScheduler::run_main).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/gameplay/animation.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {

// The simulation's time step for this frame, set by the game loop before the systems run.
// Animation time comes from here only (never from a wall clock), so a replay is exact.
struct SimulationTime {
  float dt = 0.0f;  // seconds
};

struct AnimationSettings {
  std::size_t vertex_grain = 2048;  // vertices per skinning job
  std::size_t entity_grain = 8;     // entities per pose job
};

struct AnimationStats {
  uint32_t entities = 0;
  uint64_t vertices = 0;
  uint32_t skin_jobs = 0;  // vertex ranges skinned
};

class AnimationSystem {
 public:
  // `models` is the level's SkinnedModel library that SkinnedMesh::model indexes; it must
  // outlive the system.
  explicit AnimationSystem(std::span<const SkinnedModel> models, AnimationSettings settings = {});

  // The system's body, callable directly (tests, tools, benchmarks): advances the Animators by
  // `dt` and skins every SkinnedMesh. Throws std::out_of_range for a model or clip index that
  // does not exist, std::runtime_error if a job failed.
  void update(jobs::JobScheduler& scheduler, ecs::Registry& registry, float dt);

  // Registers the system ("animate_skinned_meshes", writes Animator and SkinnedMesh) with
  // `systems`; each frame it reads `time.dt`. The system, `scheduler` and `time` must outlive
  // `systems`' frames.
  void add_to(ecs::Scheduler& systems, jobs::JobScheduler& scheduler, const SimulationTime& time);

  const AnimationStats& stats() const { return stats_; }

 private:
  struct Entry {
    Animator* animator;  // null: rest pose
    SkinnedMesh* mesh;
    const SkinnedModel* model;
    std::size_t pose_first;  // into poses_ / worlds_
    bool had_prev;           // mesh->vertices hold last frame's skinned vertices
  };
  struct Range {
    uint32_t entry;
    uint32_t first;
    uint32_t last;
    render::Bounds bounds;
  };
  template <class World>
  void run(jobs::JobScheduler& scheduler, World& world, float dt);

  std::span<const SkinnedModel> models_;
  AnimationSettings settings_;
  AnimationStats stats_;
  std::vector<Entry> entries_;
  std::vector<Range> ranges_;
  std::vector<JointPose> poses_;
  std::vector<glm::mat4> worlds_;
};

}  // namespace halogen::gameplay
