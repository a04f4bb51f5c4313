// ECS micro-benchmarks, each beside its struct-of-arrays floor measured in the same run:
// the question is how far the ECS is from the plain loop a programmer would write by hand.
// Figures and the exact command: docs/ecs.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "halogen/ecs/registry.h"

namespace {

using halogen::ecs::Entity;
using halogen::ecs::Registry;

constexpr std::size_t kEntities = 1'000'000;

struct Position {
  float x = 0, y = 0, z = 0;
};
struct Velocity {
  float x = 1, y = 2, z = 3;
};
struct Scale {
  float s = 0.5f;
};

void finish(benchmark::State& state) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kEntities));
}

// --- iteration: struct-of-arrays floor ------------------------------------------------------

// __restrict: the floor must not pay for alias checks the ECS loops might also avoid.
void BM_Iterate1_SoA(benchmark::State& state) {
  std::vector<Position> pos(kEntities);
  for (auto _ : state) {
    Position* __restrict p = pos.data();
    for (std::size_t i = 0; i < kEntities; ++i) {
      p[i].x += 1;
      p[i].y += 1;
      p[i].z += 1;
    }
    benchmark::ClobberMemory();
  }
  finish(state);
}

void BM_Iterate2_SoA(benchmark::State& state) {
  std::vector<Position> pos(kEntities);
  std::vector<Velocity> vel(kEntities);
  for (auto _ : state) {
    Position* __restrict p = pos.data();
    const Velocity* __restrict v = vel.data();
    for (std::size_t i = 0; i < kEntities; ++i) {
      p[i].x += v[i].x;
      p[i].y += v[i].y;
      p[i].z += v[i].z;
    }
    benchmark::ClobberMemory();
  }
  finish(state);
}

// Floor of the unaligned view: the same loop through a shuffled index, i.e. the random
// gather that two pools with unrelated orders force on any storage.
void BM_Iterate2_SoAGather(benchmark::State& state) {
  std::vector<Position> pos(kEntities);
  std::vector<Velocity> vel(kEntities);
  std::vector<std::uint32_t> order(kEntities);
  for (std::size_t i = 0; i < kEntities; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::mt19937 rng(12345);
  std::shuffle(order.begin(), order.end(), rng);
  for (auto _ : state) {
    Position* __restrict p = pos.data();
    const Velocity* __restrict v = vel.data();
    for (std::size_t i = 0; i < kEntities; ++i) {
      const Velocity& w = v[order[i]];
      p[i].x += w.x;
      p[i].y += w.y;
      p[i].z += w.z;
    }
    benchmark::ClobberMemory();
  }
  finish(state);
}

void BM_Iterate3_SoA(benchmark::State& state) {
  std::vector<Position> pos(kEntities);
  std::vector<Velocity> vel(kEntities);
  std::vector<Scale> scale(kEntities);
  for (auto _ : state) {
    Position* __restrict p = pos.data();
    const Velocity* __restrict v = vel.data();
    const Scale* __restrict s = scale.data();
    for (std::size_t i = 0; i < kEntities; ++i) {
      p[i].x += v[i].x * s[i].s;
      p[i].y += v[i].y * s[i].s;
      p[i].z += v[i].z * s[i].s;
    }
    benchmark::ClobberMemory();
  }
  finish(state);
}

// The same 2-component loop plus the 4-byte change-tick store the ECS does for every write:
// isolates the cost of change detection from the cost of the ECS's indirections.
void BM_Iterate2_SoAWithTicks(benchmark::State& state) {
  std::vector<Position> pos(kEntities);
  std::vector<Velocity> vel(kEntities);
  std::vector<std::uint32_t> ticks(kEntities);
  std::uint32_t tick = 1;
  for (auto _ : state) {
    Position* __restrict p = pos.data();
    const Velocity* __restrict v = vel.data();
    std::uint32_t* __restrict t = ticks.data();
    for (std::size_t i = 0; i < kEntities; ++i) {
      p[i].x += v[i].x;
      p[i].y += v[i].y;
      p[i].z += v[i].z;
      t[i] = tick;
    }
    benchmark::ClobberMemory();
    ++tick;
  }
  finish(state);
}

// --- iteration: ECS ---------------------------------------------------------------------------

std::unique_ptr<Registry> make_world(int components) {
  auto r = std::make_unique<Registry>();
  r->reserve_entities(kEntities);
  r->pool<Position>().reserve(kEntities);
  if (components >= 2) r->pool<Velocity>().reserve(kEntities);
  if (components >= 3) r->pool<Scale>().reserve(kEntities);
  for (std::size_t i = 0; i < kEntities; ++i) {
    const Entity e = r->create();
    r->emplace<Position>(e);
    if (components >= 2) r->emplace<Velocity>(e);
    if (components >= 3) r->emplace<Scale>(e);
  }
  return r;
}

void BM_Iterate1_View(benchmark::State& state) {
  auto r = make_world(1);
  auto view = r->view<Position>();
  for (auto _ : state) {
    view.each([](Position& p) {
      p.x += 1;
      p.y += 1;
      p.z += 1;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

void BM_Iterate2_View(benchmark::State& state) {
  auto r = make_world(2);
  auto view = r->view<Position, const Velocity>();
  for (auto _ : state) {
    view.each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

// Velocity emplaced in a shuffled entity order: the pools share no order, every entity costs
// a sparse lookup and a random gather. The worst case for a view; groups exist for it.
void BM_Iterate2_ViewUnaligned(benchmark::State& state) {
  auto r = std::make_unique<Registry>();
  r->reserve_entities(kEntities);
  r->pool<Position>().reserve(kEntities);
  r->pool<Velocity>().reserve(kEntities);
  std::vector<Entity> es(kEntities);
  for (Entity& e : es) {
    e = r->create();
    r->emplace<Position>(e);
  }
  std::mt19937 rng(12345);
  std::shuffle(es.begin(), es.end(), rng);
  for (Entity e : es) r->emplace<Velocity>(e);
  auto view = r->view<Position, const Velocity>();
  for (auto _ : state) {
    view.each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

void BM_Iterate3_View(benchmark::State& state) {
  auto r = make_world(3);
  auto view = r->view<Position, const Velocity, const Scale>();
  for (auto _ : state) {
    view.each([](Position& p, const Velocity& v, const Scale& s) {
      p.x += v.x * s.s;
      p.y += v.y * s.s;
      p.z += v.z * s.s;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

void BM_Iterate2_Group(benchmark::State& state) {
  auto r = make_world(2);
  auto group = r->group<Position, const Velocity>();
  for (auto _ : state) {
    group.each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

void BM_Iterate3_Group(benchmark::State& state) {
  auto r = make_world(3);
  auto group = r->group<Position, const Velocity, const Scale>();
  for (auto _ : state) {
    group.each([](Position& p, const Velocity& v, const Scale& s) {
      p.x += v.x * s.s;
      p.y += v.y * s.s;
      p.z += v.z * s.s;
    });
    benchmark::ClobberMemory();
    r->advance_frame();
  }
  finish(state);
}

// Render extraction's question, "which transforms moved this frame": 1% of 1M written, the
// changed<T> view finds them by scanning the 4-byte tick array.
void BM_ExtractChanged1Percent(benchmark::State& state) {
  auto r = make_world(1);
  std::vector<Entity> es(r->pool<Position>().entities().begin(), r->pool<Position>().entities().end());
  std::mt19937 rng(7);
  std::vector<Entity> writes(kEntities / 100);
  for (Entity& e : writes) e = es[rng() % es.size()];
  for (auto _ : state) {
    state.PauseTiming();
    r->advance_frame();
    for (Entity e : writes) r->write<Position>(e).x += 1;
    state.ResumeTiming();
    std::size_t n = 0;
    r->view<const Position>(halogen::ecs::changed<Position>).each([&](const Position&) { ++n; });
    benchmark::DoNotOptimize(n);
  }
  finish(state);
}

// --- create / destroy -------------------------------------------------------------------------

// Floor: what any generational allocator must do at least, one generation word per slot.
void BM_Create_SoA(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<std::uint32_t> generations;
    for (std::size_t i = 0; i < kEntities; ++i) generations.push_back(1);
    benchmark::DoNotOptimize(generations.data());
    state.PauseTiming();
    generations = {};
    state.ResumeTiming();
  }
  finish(state);
}

void BM_Create_Registry(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto r = std::make_unique<Registry>();
    state.ResumeTiming();
    for (std::size_t i = 0; i < kEntities; ++i) benchmark::DoNotOptimize(r->create());
    state.PauseTiming();
    r.reset();
    state.ResumeTiming();
  }
  finish(state);
}

// Floor: bump each generation and push the slot on a free list.
void BM_Destroy_SoA(benchmark::State& state) {
  std::vector<std::uint32_t> generations;
  std::vector<std::uint32_t> free_list;
  for (auto _ : state) {
    state.PauseTiming();
    generations.assign(kEntities, 1);
    free_list = {};  // grows during the loop, like the registry's free list
    state.ResumeTiming();
    for (std::size_t i = 0; i < kEntities; ++i) {
      ++generations[i];
      free_list.push_back(static_cast<std::uint32_t>(i));
    }
    benchmark::DoNotOptimize(free_list.data());
  }
  finish(state);
}

void BM_Destroy_Registry(benchmark::State& state) {
  std::vector<Entity> es(kEntities);
  for (auto _ : state) {
    state.PauseTiming();
    auto r = std::make_unique<Registry>();
    for (Entity& e : es) e = r->create();
    state.ResumeTiming();
    for (Entity e : es) r->destroy(e);
    state.PauseTiming();
    r.reset();
    state.ResumeTiming();
  }
  finish(state);
}

// Destroy with components: every destroy also swap-and-pops the entity out of 2 pools.
void BM_Destroy_RegistryWith2Components(benchmark::State& state) {
  std::vector<Entity> es;
  for (auto _ : state) {
    state.PauseTiming();
    auto r = make_world(2);
    es.assign(r->pool<Position>().entities().begin(), r->pool<Position>().entities().end());
    state.ResumeTiming();
    for (Entity e : es) r->destroy(e);
    state.PauseTiming();
    r.reset();
    state.ResumeTiming();
  }
  finish(state);
}

constexpr auto kUnit = benchmark::kMillisecond;

BENCHMARK(BM_Iterate1_SoA)->Unit(kUnit);
BENCHMARK(BM_Iterate1_View)->Unit(kUnit);
BENCHMARK(BM_Iterate2_SoA)->Unit(kUnit);
BENCHMARK(BM_Iterate2_SoAWithTicks)->Unit(kUnit);
BENCHMARK(BM_Iterate2_View)->Unit(kUnit);
BENCHMARK(BM_Iterate2_SoAGather)->Unit(kUnit);
BENCHMARK(BM_Iterate2_ViewUnaligned)->Unit(kUnit);
BENCHMARK(BM_Iterate2_Group)->Unit(kUnit);
BENCHMARK(BM_Iterate3_SoA)->Unit(kUnit);
BENCHMARK(BM_Iterate3_View)->Unit(kUnit);
BENCHMARK(BM_Iterate3_Group)->Unit(kUnit);
BENCHMARK(BM_ExtractChanged1Percent)->Unit(kUnit);
BENCHMARK(BM_Create_SoA)->Unit(kUnit);
BENCHMARK(BM_Create_Registry)->Unit(kUnit);
BENCHMARK(BM_Destroy_SoA)->Unit(kUnit);
BENCHMARK(BM_Destroy_Registry)->Unit(kUnit);
BENCHMARK(BM_Destroy_RegistryWith2Components)->Unit(kUnit)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
