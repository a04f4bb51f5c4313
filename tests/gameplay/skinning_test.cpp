// Linear-blend skinning: the Fox through AnimationSystem against a plain double-precision
// reference written here (its own sampler, hierarchy walk and per-vertex blend), SimpleSkin's
// vertices where the glTF spec puts them, bit-identical output for 1 and N workers, and the
// system driven by the simulation's dt inside the ECS scheduler.
#include <cstdio>
#include <cstring>
#include <functional>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/ecs/scheduler.h"
#include "halogen/gameplay/animation_system.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/job_executor.h"
#include "halogen/gameplay/skinning.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/spu_jobs/scheduler.h"

namespace halogen::gameplay {
namespace {

const render::SceneAsset& fox() {
  static const render::SceneAsset asset = render::load_gltf(render::asset_path("gltf/Fox/Fox.glb"));
  return asset;
}

// --- the reference: doubles, no shared code with gameplay/animation.cpp or skinning.cpp ---

glm::dvec4 ref_sample(const render::AnimationSampler& s, bool rotation, double t) {
  auto key = [&](std::size_t k) { return glm::dvec4(s.values[k]); };
  const std::size_t n = s.times.size();
  if (t <= s.times[0]) return key(0);
  if (t >= s.times[n - 1]) return key(n - 1);
  std::size_t k = 0;
  while (!(t >= s.times[k] && t < s.times[k + 1])) ++k;  // the Fox's clips are LINEAR
  const double u = (t - s.times[k]) / (double(s.times[k + 1]) - s.times[k]);
  if (!rotation) return key(k) * (1.0 - u) + key(k + 1) * u;
  const glm::dquat a(key(k).w, key(k).x, key(k).y, key(k).z), b(key(k + 1).w, key(k + 1).x, key(k + 1).y, key(k + 1).z);
  const glm::dquat q = glm::normalize(glm::slerp(a, b, u));  // glm's slerp takes the short path
  return glm::dvec4(q.x, q.y, q.z, q.w);
}

struct RefVertex {
  glm::dvec3 position;
  glm::dvec3 normal;
};

std::vector<RefVertex> ref_skin(const render::SceneAsset& a, uint32_t clip, double t, uint32_t skin_index = 0) {
  const std::size_t n = a.nodes.size();
  std::vector<glm::dvec3> tr(n), sc(n);
  std::vector<glm::dquat> rot(n);
  for (std::size_t i = 0; i < n; ++i) {
    tr[i] = a.nodes[i].translation;
    sc[i] = a.nodes[i].scale;
    rot[i] = glm::dquat(a.nodes[i].rotation);
  }
  if (clip < a.animations.size())
    for (const render::AnimationChannel& c : a.animations[clip].channels) {
      const glm::dvec4 v = ref_sample(a.animations[clip].samplers[c.sampler], c.path == render::AnimationPath::rotation, t);
      if (c.path == render::AnimationPath::translation) tr[c.node] = glm::dvec3(v);
      if (c.path == render::AnimationPath::scale) sc[c.node] = glm::dvec3(v);
      if (c.path == render::AnimationPath::rotation) rot[c.node] = glm::dquat(v.w, v.x, v.y, v.z);
    }
  std::function<glm::dmat4(std::size_t)> global = [&](std::size_t i) {
    const glm::dmat4 local = glm::translate(glm::dmat4(1.0), tr[i]) * glm::mat4_cast(rot[i]) * glm::scale(glm::dmat4(1.0), sc[i]);
    return a.nodes[i].parent < 0 ? local : global(std::size_t(a.nodes[i].parent)) * local;
  };
  const render::SkinAsset& skin = a.skins[skin_index];
  std::vector<glm::dmat4> joint(skin.joints.size());
  for (std::size_t j = 0; j < joint.size(); ++j) joint[j] = global(skin.joints[j]) * glm::dmat4(skin.inverse_bind[j]);
  std::vector<RefVertex> out;
  for (const render::InstanceAsset& inst : a.instances) {
    if (inst.skin != int32_t(skin_index)) continue;
    for (const render::PrimitiveAsset& p : a.meshes[inst.mesh].primitives)
      for (uint32_t i = 0; i < p.vertex_count; ++i) {
        const render::SkinVertex& s = a.skin_vertices[std::size_t(p.skin_first) + i];
        const render::Vertex& v = a.vertices[std::size_t(p.vertex_offset) + i];
        glm::dmat4 m(0.0);
        for (int k = 0; k < 4; ++k) m += double(s.weights[k]) * joint[s.joints[k]];
        const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(m));
        out.push_back({glm::dvec3(m * glm::dvec4(glm::dvec3(v.position), 1.0)),
                       glm::normalize(normal_matrix * glm::dvec3(v.normal))});
      }
  }
  return out;
}

// --- helpers ---

struct World {
  std::vector<SkinnedModel> models;
  ecs::Registry registry;
  std::vector<ecs::Entity> entities;
  explicit World(const render::SceneAsset& asset) { models.push_back(make_skinned_model(asset, 0)); }
  ecs::Entity spawn(uint32_t clip, float time, float speed = 1.0f) {
    const ecs::Entity e = registry.create();
    registry.emplace<SkinnedMesh>(e, SkinnedMesh{0});
    Animator a;
    a.clip = clip;
    a.time = time;
    a.speed = speed;
    registry.emplace<Animator>(e, a);
    entities.push_back(e);
    return e;
  }
};

void run_update(AnimationSystem& system, ecs::Registry& registry, float dt, uint32_t workers) {
  jobs::SchedulerConfig config;
  config.threads = workers;
  jobs::JobScheduler scheduler(config);
  const jobs::JobStatus status = scheduler.run_main([&] { system.update(scheduler, registry, dt); });
  ASSERT_TRUE(status.ok()) << status.message;
}

float diagonal(const render::Bounds& b) { return glm::length(b.max - b.min); }

TEST(Skinning, FoxMatchesTheDoublePrecisionReferenceAtSeveralTimesOfEveryClip) {
  World w(fox());
  const float size = diagonal(w.models[0].rest_bounds);
  ASSERT_GT(size, 100.0f);  // the Fox is ~2 m long in centimetres
  struct Case {
    uint32_t clip;
    float time;
  };
  const std::vector<Case> cases = {{0, 0.0f}, {0, 1.37f}, {0, 3.01f}, {1, 0.2f}, {1, 0.45f}, {1, 0.61f}, {2, 0.1f},
                                   {2, 0.33f}};
  for (const Case& c : cases) w.spawn(c.clip, c.time);
  AnimationSystem system(w.models);
  run_update(system, w.registry, 0.0f, 2);
  double worst_position = 0.0, worst_normal = 0.0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const SkinnedMesh& mesh = w.registry.get<SkinnedMesh>(w.entities[i]);
    const std::vector<RefVertex> ref = ref_skin(fox(), cases[i].clip, cases[i].time);
    ASSERT_EQ(mesh.vertices.size(), ref.size());
    for (std::size_t v = 0; v < ref.size(); ++v) {
      worst_position = std::max(worst_position, glm::length(glm::dvec3(mesh.vertices[v].position) - ref[v].position));
      worst_normal = std::max(worst_normal, glm::length(glm::dvec3(mesh.vertices[v].normal) - ref[v].normal));
    }
    // Animated poses differ from the rest pose (the test would pass vacuously otherwise).
    if (cases[i].time > 0.0f) {
      EXPECT_GT(glm::length(mesh.vertices[0].position - fox().vertices[0].position), 1e-3f) << "case " << i;
    }
  }
  RecordProperty("max_position_error_relative", std::to_string(worst_position / size));
  std::printf("Fox vs double reference: max position error %.3g (%.3g of the model's %.1f diagonal), max normal error %.3g\n",
              worst_position, worst_position / size, size, worst_normal);
  EXPECT_LT(worst_position / size, 1e-5);  // asked: < 1e-4
  EXPECT_LT(worst_normal, 1e-4);
}

TEST(Skinning, FoxWeightsAreRenormalisedToOne) {
  for (const render::SkinVertex& v : fox().skin_vertices)
    ASSERT_NEAR(double(v.weights[0]) + v.weights[1] + v.weights[2] + v.weights[3], 1.0, 1e-6);
}

TEST(Skinning, SimpleSkinVerticesLandWhereTheSpecPutsThem) {
  const render::SceneAsset asset = render::load_gltf(render::asset_path("gltf/SimpleSkin/SimpleSkin.gltf"));
  World w(asset);
  w.spawn(0, 1.0f);  // key 3 (1 s): joint 1 turned 90 degrees about z
  AnimationSystem system(w.models);
  run_update(system, w.registry, 0.0f, 1);
  const SkinnedMesh& mesh = w.registry.get<SkinnedMesh>(w.entities[0]);
  ASSERT_EQ(mesh.vertices.size(), 10u);
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-3f; };
  EXPECT_TRUE(near(mesh.vertices[0].position, {-0.5f, 0.0f, 0.0f}));   // on joint 0: shifted only
  EXPECT_TRUE(near(mesh.vertices[4].position, {-0.25f, 0.75f, 0.0f}));  // half and half
  EXPECT_TRUE(near(mesh.vertices[8].position, {-1.0f, 0.5f, 0.0f}));    // on joint 1: turned
  EXPECT_TRUE(near(mesh.vertices[9].position, {-1.0f, 1.5f, 0.0f}));
  const std::vector<RefVertex> ref = ref_skin(asset, 0, 1.0);
  for (std::size_t v = 0; v < ref.size(); ++v)
    EXPECT_LT(glm::length(glm::dvec3(mesh.vertices[v].position) - ref[v].position), 1e-5) << v;
  EXPECT_NEAR(mesh.bounds.min.x, -1.0f, 1e-3f);
}

TEST(Skinning, KernelKeepsNormalsPerpendicularUnderNonUniformScale) {
  render::Vertex v{};
  v.position = {1, 1, 0};
  v.normal = glm::normalize(glm::vec3(1, 1, 0));
  v.tangent = glm::vec4(glm::normalize(glm::vec3(-1, 1, 0)), -1.0f);
  const render::SkinVertex s{};  // joint 0, weight 1
  const glm::mat4 m = glm::scale(glm::mat4(1.0f), glm::vec3(4.0f, 1.0f, 1.0f));
  render::Vertex out{};
  skin_vertices(std::span(&v, 1), std::span(&s, 1), std::span(&m, 1), std::span(&out, 1));
  EXPECT_NEAR(glm::dot(out.normal, glm::vec3(out.tangent)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(out.normal), 1.0f, 1e-6f);
  EXPECT_EQ(out.tangent.w, -1.0f);
  EXPECT_EQ(out.position, glm::vec3(4, 1, 0));
}

TEST(AnimationSystem, SkinnedVerticesAreBitIdenticalForOneAndManyWorkers) {
  auto run = [](uint32_t workers) {
    World w(fox());
    for (int i = 0; i < 7; ++i) w.spawn(uint32_t(i % 3), 0.13f * float(i), 1.0f + 0.1f * float(i));
    AnimationSettings settings;
    settings.vertex_grain = 300;  // ranges that do not divide the Fox's 1728 vertices
    settings.entity_grain = 2;
    AnimationSystem system(w.models, settings);
    for (int frame = 0; frame < 3; ++frame) run_update(system, w.registry, 1.0f / 30.0f, workers);
    std::vector<std::byte> bytes;
    w.registry.view<const SkinnedMesh>().each([&](const SkinnedMesh& m) {
      const auto* v = reinterpret_cast<const std::byte*>(m.vertices.data());
      bytes.insert(bytes.end(), v, v + m.vertices.size() * sizeof(render::Vertex));
      const auto* p = reinterpret_cast<const std::byte*>(m.prev_positions.data());
      bytes.insert(bytes.end(), p, p + m.prev_positions.size() * sizeof(glm::vec3));
      const auto* b = reinterpret_cast<const std::byte*>(&m.bounds);
      bytes.insert(bytes.end(), b, b + sizeof m.bounds);
    });
    EXPECT_EQ(system.stats().skin_jobs, 7u * 6u);
    return bytes;
  };
  const std::vector<std::byte> one = run(1);
  ASSERT_FALSE(one.empty());
  for (uint32_t workers : {2u, 4u}) {
    const std::vector<std::byte> many = run(workers);
    ASSERT_EQ(one.size(), many.size());
    EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size()), 0) << workers << " workers";
  }
}

TEST(AnimationSystem, TimeAdvancesBySimulationDtTimesSpeedAndWraps) {
  World w(fox());
  const ecs::Entity looping = w.spawn(1, 0.0f, 2.0f);
  const ecs::Entity once = w.spawn(1, 0.0f, 1.0f);
  w.registry.write<Animator>(once).loop = false;
  const ecs::Entity paused = w.spawn(1, 0.25f);
  w.registry.write<Animator>(paused).playing = false;
  const float duration = fox().animations[1].duration;
  AnimationSystem system(w.models);
  const float dt = 0.1f;
  const int frames = int(std::ceil(duration / dt)) + 3;
  for (int i = 0; i < frames; ++i) run_update(system, w.registry, dt, 2);
  double expected = 0.0;  // the clock is a double (docs/STABILITY.md "Time")
  for (int i = 0; i < frames; ++i) expected = clip_time(expected + double(dt) * 2.0, double(duration), true);
  EXPECT_DOUBLE_EQ(w.registry.get<Animator>(looping).time, expected);
  EXPECT_LT(w.registry.get<Animator>(looping).time, duration);
  EXPECT_DOUBLE_EQ(w.registry.get<Animator>(once).time, duration);  // held on the last frame
  EXPECT_DOUBLE_EQ(w.registry.get<Animator>(paused).time, 0.25);
}

TEST(AnimationSystem, PreviousPositionsAreLastFramesAndEqualTheCurrentOnTheFirstFrame) {
  World w(fox());
  const ecs::Entity e = w.spawn(2, 0.0f);
  AnimationSystem system(w.models);
  run_update(system, w.registry, 0.05f, 2);
  const SkinnedMesh& m = w.registry.get<SkinnedMesh>(e);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) ASSERT_EQ(m.prev_positions[v], m.vertices[v].position);
  const std::vector<render::Vertex> first = m.vertices;
  run_update(system, w.registry, 0.05f, 2);
  std::size_t moved = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    ASSERT_EQ(m.prev_positions[v], first[v].position);
    moved += m.vertices[v].position != first[v].position ? 1 : 0;
  }
  EXPECT_GT(moved, m.vertices.size() / 2) << "the run moves most of the Fox in 50 ms";
}

TEST(AnimationSystem, RunsInsideTheEcsSchedulerOnTheJobExecutorWithTheSimulationDt) {
  World w(fox());
  const ecs::Entity e = w.spawn(1, 0.0f);
  const ecs::Entity rest = w.registry.create();  // no Animator: skinned in its rest pose
  w.registry.emplace<SkinnedMesh>(rest, SkinnedMesh{0});
  AnimationSystem system(w.models);
  SimulationTime time;
  ecs::Scheduler systems;
  jobs::JobScheduler scheduler({.threads = 2});
  system.add_to(systems, scheduler, time);
  JobExecutor executor(scheduler);
  for (int frame = 0; frame < 4; ++frame) {
    time.dt = 0.125f;
    const jobs::JobStatus status = scheduler.run_main([&] { systems.run_frame(w.registry, executor); });
    ASSERT_TRUE(status.ok()) << status.message;
    w.registry.advance_frame();
  }
  EXPECT_FLOAT_EQ(w.registry.get<Animator>(e).time, clip_time(0.5f, fox().animations[1].duration, true));
  EXPECT_EQ(w.registry.get<SkinnedMesh>(e).skinned_frames, 4u);
  const std::vector<RefVertex> ref = ref_skin(fox(), UINT32_MAX, 0.0);  // the rest pose
  const SkinnedMesh& r = w.registry.get<SkinnedMesh>(rest);
  ASSERT_EQ(r.vertices.size(), ref.size());
  for (std::size_t v = 0; v < ref.size(); ++v)
    ASSERT_LT(glm::length(glm::dvec3(r.vertices[v].position) - ref[v].position), 1e-3);
}

TEST(AnimationSystem, UnknownModelOrClipIsAClearError) {
  World w(fox());
  w.spawn(9, 0.0f);
  AnimationSystem system(w.models);
  jobs::JobScheduler scheduler({.threads = 1});
  const jobs::JobStatus status = scheduler.run_main([&] { system.update(scheduler, w.registry, 0.0f); });
  ASSERT_FALSE(status.ok());
  EXPECT_NE(std::string(status.message).find("Animator names clip 9 of 3"), std::string::npos) << status.message;
}

}  // namespace
}  // namespace halogen::gameplay
