// Collision world and player cost on a level of ~50k triangles: a rolling 100 x 100 m terrain
// (20,000 triangles) with 2,500 boxes on it (30,000), built through a render::SceneAsset like
// a loaded level, walled in. Ray casts per second (shots: 200 m; "use": 2 m; and the brute
// force every BVH answer must equal), capsule sweeps of one tick's walk, the BVH build, and
// one PlayerController tick with a scripted random walk. Command and figures:
// docs/BENCHMARKS.md, "Collision and player (issue 6)".
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "halogen/gameplay/collision.h"
#include "halogen/gameplay/player.h"
#include "halogen/render/procedural.h"

namespace {

using namespace halogen;
using gameplay::CollisionWorld;

constexpr int kTerrainCells = 100;  // per side, 1 m each: 2 triangles per cell
constexpr int kBoxes = 2500;

float terrain_height(float x, float z) { return 0.4f * std::sin(0.15f * x) * std::cos(0.11f * z); }

render::SceneAsset make_level_asset() {
  render::SceneAsset scene;
  const uint32_t mat = render::add_material(scene, {});
  // Terrain as one mesh.
  render::PrimitiveAsset prim;
  prim.first_index = 0;
  prim.vertex_offset = 0;
  prim.material = mat;
  const int n = kTerrainCells;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = static_cast<float>(i) - n / 2.0f, z = static_cast<float>(j) - n / 2.0f;
      scene.vertices.push_back({{x, terrain_height(x, z), z}, {0, 1, 0}, {1, 0, 0, 1}, {x, z}});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = static_cast<uint32_t>(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
      scene.indices.insert(scene.indices.end(), {a, c, b, b, c, d});
    }
  prim.index_count = static_cast<uint32_t>(scene.indices.size());
  scene.meshes.push_back({"terrain", {prim}});
  scene.instances.push_back({0, glm::mat4(1.0f)});
  // Boxes: one mesh per box (as procedural.h makes them), random sizes and turns.
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> pos(-46.0f, 46.0f), size(0.15f, 1.5f), turn(0.0f, 6.28f);
  for (int i = 0; i < kBoxes; ++i) {
    const float x = pos(rng), z = pos(rng);
    const glm::vec3 h(size(rng), size(rng), size(rng));
    render::add_box(scene, h,
                    glm::rotate(glm::translate(glm::mat4(1.0f), {x, terrain_height(x, z) + h.y * 0.8f, z}), turn(rng),
                                {0, 1, 0}),
                    mat);
  }
  return scene;
}

CollisionWorld make_level() {
  const render::SceneAsset scene = make_level_asset();
  CollisionWorld w;
  for (uint32_t i = 0; i < scene.instances.size(); ++i) w.add_scene_instance(scene, i, i);
  for (float s : {-1.0f, 1.0f}) {
    w.add_box({51, 5, 0.5f}, glm::translate(glm::mat4(1.0f), {0, 3, s * 50.5f}));
    w.add_box({0.5f, 5, 51}, glm::translate(glm::mat4(1.0f), {s * 50.5f, 3, 0}));
  }
  w.build();
  return w;
}

const CollisionWorld& level() {
  static const CollisionWorld w = make_level();
  return w;
}

struct Ray {
  glm::vec3 origin, dir;
};

// Shots from eye height in any horizontal direction, a little up or down.
std::vector<Ray> make_rays(std::size_t count) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-45.0f, 45.0f), angle(0.0f, 6.2831853f), pitch(-0.3f, 0.2f);
  std::vector<Ray> rays(count);
  for (Ray& r : rays) {
    const float x = pos(rng), z = pos(rng), a = angle(rng), p = pitch(rng);
    r.origin = {x, terrain_height(x, z) + 1.65f, z};
    r.dir = {std::cos(a) * std::cos(p), std::sin(p), std::sin(a) * std::cos(p)};
  }
  return rays;
}

void ray_bench(benchmark::State& state, float range, bool brute) {
  const CollisionWorld& w = level();
  const std::vector<Ray> rays = make_rays(4096);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 4095];
    const auto hit = brute ? w.raycast_brute_force(r.origin, r.dir, range) : w.raycast(r.origin, r.dir, range);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["triangles"] = w.triangle_count();
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_RayCast200m(benchmark::State& state) { ray_bench(state, 200.0f, false); }
void BM_RayCastUse2m(benchmark::State& state) { ray_bench(state, 2.0f, false); }
void BM_RayCastBruteForce200m(benchmark::State& state) { ray_bench(state, 200.0f, true); }

// One tick's walk of the standing player's capsule (5 m/s at 60 Hz, any direction), and a
// 50 m/s one.
void sweep_bench(benchmark::State& state, float length) {
  const CollisionWorld& w = level();
  const std::vector<Ray> rays = make_rays(4096);
  const gameplay::PlayerSettings settings;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Ray& r = rays[i++ & 4095];
    const glm::vec3 feet = r.origin - glm::vec3(0.0f, 1.6f, 0.0f);
    const auto hit = w.sweep_capsule(gameplay::player_capsule(settings, feet, false), r.dir * length);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_CapsuleSweepWalkTick(benchmark::State& state) { sweep_bench(state, 5.0f / 60.0f); }
void BM_CapsuleSweep50mps(benchmark::State& state) { sweep_bench(state, 50.0f / 60.0f); }

void BM_BuildBvh(benchmark::State& state) {
  const render::SceneAsset scene = make_level_asset();
  for (auto _ : state) {
    CollisionWorld w;
    for (uint32_t i = 0; i < scene.instances.size(); ++i) w.add_scene_instance(scene, i, i);
    w.build();
    benchmark::DoNotOptimize(w.stats().bvh_nodes);
    state.counters["triangles"] = w.triangle_count();
    state.counters["nodes"] = w.stats().bvh_nodes;
    state.counters["depth"] = w.stats().bvh_depth;
  }
}

// One 60 Hz tick: look, walk (with jumps, crouches and shots) through the boxes.
void BM_PlayerTick(benchmark::State& state) {
  const CollisionWorld& w = level();
  std::mt19937 rng(8);
  std::vector<gameplay::PlayerInput> inputs(8192);
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    auto unit = [&] { return static_cast<float>(rng() >> 8) * (2.0f / 16777216.0f) - 1.0f; };
    gameplay::PlayerInput& in = inputs[t];
    in.move = {unit() * 0.5f, 1.0f};
    in.look_delta = {unit() * 0.08f, unit() * 0.01f};
    in.jump = rng() % 60 == 0;
    in.crouch = (t / 200) % 5 == 4;
    in.fire = rng() % 10 == 0;
  }
  gameplay::PlayerController p;
  p.spawn({0.0f, terrain_height(0, 0) + 0.5f, 0.0f});
  std::size_t t = 0;
  uint64_t step_ups = 0, pushes = 0;
  for (auto _ : state) {
    const gameplay::PlayerTickResult r = p.update(w, inputs[t++ & 8191], 1.0f / 60.0f);
    step_ups += r.stepped_up;
    pushes += r.depenetration_pushes;
    benchmark::DoNotOptimize(p.state().position);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["step_ups"] = static_cast<double>(step_ups);
  state.counters["skin_pushes_per_tick"] = static_cast<double>(pushes) / static_cast<double>(state.iterations());
}

}  // namespace

BENCHMARK(BM_RayCast200m);
BENCHMARK(BM_RayCastUse2m);
BENCHMARK(BM_RayCastBruteForce200m)->Iterations(300);
BENCHMARK(BM_CapsuleSweepWalkTick);
BENCHMARK(BM_CapsuleSweep50mps);
BENCHMARK(BM_BuildBvh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlayerTick);

BENCHMARK_MAIN();
