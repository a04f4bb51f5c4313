// Scheduler: conflict-free parallelism, registration order among conflicting systems,
// deterministic graphs and results, sync points, declared-access enforcement.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "halogen/ecs/scheduler.h"
#include "halogen/ecs/serial_executor.h"
#include "test_components.h"
#include "thread_pool_executor.h"

namespace halogen::ecs {
namespace {

using test::A;
using test::B;
using test::C;
using test::Health;
using test::Position;
using test::ThreadPoolExecutor;
using test::Velocity;

using Clock = std::chrono::steady_clock;

// Tracks, per component, how many systems currently read and write it; any overlap that the
// declarations forbid is counted.
struct AccessMonitor {
  std::array<std::atomic<int>, 4> readers{};
  std::array<std::atomic<int>, 4> writers{};
  std::atomic<int> violations{0};

  void enter(const std::vector<int>& reads, const std::vector<int>& writes) {
    for (int c : writes) {
      if (writers[c].fetch_add(1) != 0 || readers[c].load() != 0) ++violations;
    }
    for (int c : reads) {
      readers[c].fetch_add(1);
      if (writers[c].load() != 0) ++violations;
    }
  }
  void leave(const std::vector<int>& reads, const std::vector<int>& writes) {
    for (int c : reads) readers[c].fetch_sub(1);
    for (int c : writes) writers[c].fetch_sub(1);
  }
};

template <int I> struct Comp { int v = 0; };

Access access_for(const std::vector<int>& reads, const std::vector<int>& writes) {
  Access a;
  for (int c : reads) {
    switch (c) { case 0: a.read<Comp<0>>(); break; case 1: a.read<Comp<1>>(); break;
                 case 2: a.read<Comp<2>>(); break; default: a.read<Comp<3>>(); break; }
  }
  for (int c : writes) {
    switch (c) { case 0: a.write<Comp<0>>(); break; case 1: a.write<Comp<1>>(); break;
                 case 2: a.write<Comp<2>>(); break; default: a.write<Comp<3>>(); break; }
  }
  return a;
}

void busy_for(std::chrono::microseconds d) {
  const auto until = Clock::now() + d;
  while (Clock::now() < until) std::this_thread::yield();
}

struct Decl {
  std::vector<int> reads, writes;
};

const std::vector<Decl> kMix = {
    {{1}, {0}},     // 0: W0 R1
    {{0}, {}},      // 1: R0
    {{}, {1}},      // 2: W1
    {{2}, {3}},     // 3: W3 R2
    {{0, 2}, {}},   // 4: R0 R2
    {{}, {0}},      // 5: W0
    {{3}, {}},      // 6: R3
    {{1, 3}, {2}},  // 7: W2 R1 R3
};

bool conflict(const Decl& a, const Decl& b) {
  auto touches = [](const Decl& d, int c) {
    return std::find(d.reads.begin(), d.reads.end(), c) != d.reads.end() ||
           std::find(d.writes.begin(), d.writes.end(), c) != d.writes.end();
  };
  for (int c : a.writes) if (touches(b, c)) return true;
  for (int c : b.writes) if (touches(a, c)) return true;
  return false;
}

TEST(Scheduler, ConflictingSystemsNeverOverlapAndRunInRegistrationOrder) {
  Registry r;
  Scheduler s;
  AccessMonitor monitor;
  std::atomic<int> clock{0};
  std::array<std::atomic<int>, 8> started{}, finished{};
  for (std::size_t i = 0; i < kMix.size(); ++i) {
    s.add_system(std::string("mix").append(std::to_string(i)), access_for(kMix[i].reads, kMix[i].writes),
                 [&, i](SystemContext&) {
                   started[i] = clock.fetch_add(1);
                   monitor.enter(kMix[i].reads, kMix[i].writes);
                   busy_for(std::chrono::microseconds(200));
                   monitor.leave(kMix[i].reads, kMix[i].writes);
                   finished[i] = clock.fetch_add(1);
                 });
  }
  ThreadPoolExecutor pool(4);
  for (int frame = 0; frame < 40; ++frame) {
    s.run_frame(r, pool);
    for (std::size_t i = 0; i < kMix.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (conflict(kMix[i], kMix[j])) {
          ASSERT_LT(finished[j], started[i]) << "system " << j << " must finish before " << i;
        }
      }
    }
  }
  EXPECT_EQ(monitor.violations, 0);
}

// Two systems that can only both finish if they run at the same time.
struct Rendezvous {
  std::atomic<int> arrived{0};
  std::atomic<int> met{0};
  void arrive() {
    arrived.fetch_add(1);
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (arrived.load() < 2 && Clock::now() < deadline) std::this_thread::yield();
    if (arrived.load() >= 2) met.fetch_add(1);
  }
};

TEST(Scheduler, NonConflictingSystemsOverlapOnAThreadPool) {
  Registry r;
  Scheduler s;
  Rendezvous rv;
  s.add_system("physics", Access{}.write<Position>().read<Velocity>(), [&](SystemContext&) { rv.arrive(); });
  s.add_system("regen", Access{}.write<Health>(), [&](SystemContext&) { rv.arrive(); });
  ASSERT_TRUE(s.graph().nodes[1].predecessors.empty());
  ThreadPoolExecutor pool(2);
  s.run_frame(r, pool);
  EXPECT_EQ(rv.met, 2) << "the two systems never ran at the same time";
}

TEST(Scheduler, ConflictingSystemsDoNotMeetEvenWhenTheyTry) {
  // Negative control for the rendezvous above: declared conflict, so one must time out. Short
  // deadline: this test waits it out once.
  Registry r;
  Scheduler s;
  std::atomic<int> arrived{0}, met{0};
  auto try_meet = [&](SystemContext&) {
    arrived.fetch_add(1);
    const auto deadline = Clock::now() + std::chrono::milliseconds(200);
    while (arrived.load() < 2 && Clock::now() < deadline) std::this_thread::yield();
    if (arrived.load() >= 2 && Clock::now() < deadline) met.fetch_add(1);
  };
  s.add_system("writer", Access{}.write<Position>(), try_meet);
  s.add_system("reader", Access{}.read<Position>(), try_meet);
  ThreadPoolExecutor pool(2);
  s.run_frame(r, pool);
  EXPECT_LE(met, 1);
  EXPECT_EQ(s.graph().nodes[1].predecessors, std::vector<std::uint32_t>{0});
}

void register_game(Scheduler& s) {
  auto noop = [](SystemContext&) {};
  s.add_system("move", Access{}.write<Position>().read<Velocity>(), noop);   // 0
  s.add_system("damp", Access{}.write<Velocity>(), noop);                    // 1
  s.add_system("regen", Access{}.write<Health>(), noop);                     // 2
  s.add_system("extract", Access{}.read<Position>(), noop);                  // 3
  s.add_system("steer", Access{}.read<Position>().write<Velocity>(), noop);  // 4
  s.add_sync_point();
  s.add_system("spawn", Access{}.exclusive(), noop);                         // 5
  s.add_system("hud", Access{}.read<Health>(), noop);                        // 6
}

TEST(Scheduler, FrameGraphHasExactlyTheConflictEdgesTransitivelyReduced) {
  Scheduler s;
  register_game(s);
  const FrameGraph& g = s.graph();
  ASSERT_EQ(g.nodes.size(), 7u);
  using V = std::vector<std::uint32_t>;
  EXPECT_EQ(g.nodes[0].predecessors, V{});
  EXPECT_EQ(g.nodes[1].predecessors, V{0});   // move reads Velocity
  EXPECT_EQ(g.nodes[2].predecessors, V{});
  EXPECT_EQ(g.nodes[3].predecessors, V{0});   // move writes Position
  EXPECT_EQ(g.nodes[4].predecessors, V{1});   // 0 -> 4 implied through 1
  EXPECT_EQ(g.nodes[5].predecessors, V{});    // new stage
  EXPECT_EQ(g.nodes[6].predecessors, V{5});   // exclusive conflicts with all
  EXPECT_EQ(g.nodes[0].successors, (V{1, 3}));
  EXPECT_EQ(g.stage_count(), 2u);
  EXPECT_EQ(g.nodes[5].stage, 1u);
}

TEST(Scheduler, FrameGraphIsIdenticalAcrossSchedulersAndFrames) {
  Scheduler first, second;
  register_game(first);
  register_game(second);
  const FrameGraph before = first.graph();
  EXPECT_EQ(before, second.graph());
  EXPECT_EQ(before.describe(), second.graph().describe());
  Registry r;
  ThreadPoolExecutor pool(3);
  for (int i = 0; i < 10; ++i) first.run_frame(r, pool);
  EXPECT_EQ(first.graph(), before);
  EXPECT_EQ(before.describe(),
            "[0] 0 move <-\n[0] 1 damp <- 0\n[0] 2 regen <-\n[0] 3 extract <- 0\n"
            "[0] 4 steer <- 1\n[1] 5 spawn <-\n[1] 6 hud <- 5\n");
}

TEST(Scheduler, UndeclaredComponentAccessIsACheckedError) {
  Registry r;
  const Entity e = r.create();
  r.emplace<Position>(e);
  Scheduler s;
  s.add_system("sneaky", Access{}.read<Position>(), [](SystemContext& ctx) {
    ctx.view<Position>().each([](Position& p) { p.x = 1; });  // write without declaring it
  });
  SerialExecutor serial;
  EXPECT_ECS_CHECK_FAILS(s.run_frame(r, serial));
  EXPECT_FLOAT_EQ(r.get<Position>(e).x, 0.f);
}

TEST(Scheduler, SyncPointMakesEarlierCommandsVisibleToLaterStages) {
  Registry r;
  Scheduler s;
  int seen_in_stage0 = -1, seen_in_stage1 = -1;
  s.add_system("spawner", Access{}.read<Health>(), [&](SystemContext& ctx) {
    seen_in_stage0 = static_cast<int>(ctx.view<const Health>().size_hint());
    const Entity p = ctx.commands().create();
    ctx.commands().emplace<Health>(p, 100);
  });
  s.add_sync_point();
  s.add_system("counter", Access{}.read<Health>(), [&](SystemContext& ctx) {
    seen_in_stage1 = static_cast<int>(ctx.view<const Health>().size_hint());
  });
  SerialExecutor serial;
  const FrameResult res = s.run_frame(r, serial);
  EXPECT_EQ(seen_in_stage0, 0);
  EXPECT_EQ(seen_in_stage1, 1);
  EXPECT_EQ(res.commands_applied, 2u);
  EXPECT_EQ(r.size<Health>(), 1u);
}

TEST(Scheduler, CommandsMergeInRegistrationOrderWhateverFinishesFirst) {
  Registry r;
  const Entity target = r.create();
  Scheduler s;
  // Non-conflicting (commands do not count as access), so they may run concurrently; the
  // first-registered one is made to finish last.
  s.add_system("slow", Access{}, [&](SystemContext& ctx) {
    busy_for(std::chrono::milliseconds(20));
    ctx.commands().emplace<A>(target, 1);
    ctx.commands().create();
  });
  s.add_system("fast", Access{}, [&](SystemContext& ctx) {
    ctx.commands().emplace<A>(target, 2);
    const Entity p = ctx.commands().create();
    ctx.commands().emplace<B>(p, 7);
  });
  ThreadPoolExecutor pool(2);
  s.run_frame(r, pool);
  EXPECT_EQ(r.get<A>(target).v, 2);  // fast's buffer applied last
  std::vector<Entity> with_b;
  r.view<const B>().each([&](Entity e, const B&) { with_b.push_back(e); });
  ASSERT_EQ(with_b.size(), 1u);
  EXPECT_EQ(with_b[0].index, 2u);  // slow's create came first: index 1
}

TEST(Scheduler, SystemExceptionIsRethrownAndItsStageCommandsDiscarded) {
  Registry r;
  Scheduler s;
  s.add_system("ok", Access{}, [](SystemContext& ctx) { ctx.commands().create(); });
  s.add_system("bad", Access{}, [](SystemContext&) { throw std::runtime_error("boom"); });
  ThreadPoolExecutor pool(2);
  EXPECT_THROW(s.run_frame(r, pool), std::runtime_error);
  EXPECT_EQ(r.alive(), 0u);
}

TEST(Scheduler, MayBeDestroyedRightAfterRunFrameWhileTheExecutorLivesOn) {
  // Worker threads outlive each scheduler; a task touching the scheduler after run_frame
  // returned would be a use-after-free. Smoke test only: the window (between a task's last
  // counter decrement and its return) is too narrow to hit reliably, even under ASan; the
  // guarantee comes from Scheduler::in_flight_.
  ThreadPoolExecutor pool(3);
  Registry r;
  std::atomic<int> runs{0};
  for (int i = 0; i < 200; ++i) {
    Scheduler s;
    for (int k = 0; k < 4; ++k) s.add_system(std::to_string(k), Access{}, [&](SystemContext&) { ++runs; });
    s.run_frame(r, pool);
  }
  EXPECT_EQ(runs, 800);
}

// A small game whose systems read, write and spawn/destroy through commands.
std::uint64_t simulate(SystemExecutor& executor) {
  Registry r;
  for (int i = 0; i < 200; ++i) {
    const Entity e = r.create();
    r.emplace<Position>(e, float(i), 0.f, 0.f);
    r.emplace<Velocity>(e, 1.f, float(i % 7), 0.f);
    r.emplace<Health>(e, 50 + i % 50);
  }
  Scheduler s;
  s.add_system("move", Access{}.write<Position>().read<Velocity>(), [](SystemContext& ctx) {
    ctx.view<Position, const Velocity>().each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
    });
  });
  s.add_system("decay", Access{}.write<Health>(), [](SystemContext& ctx) {
    ctx.view<Health>().each([&](Entity e, Health& h) {
      h.value -= 3;
      if (h.value <= 0) ctx.commands().destroy(e);
    });
  });
  s.add_system("spawn", Access{}.read<Position>(), [](SystemContext& ctx) {
    ctx.view<const Position>().each([&](Entity, const Position& p) {
      if (static_cast<int>(p.x) % 97 == 0) {
        const Entity child = ctx.commands().create();
        ctx.commands().emplace<Position>(child, p.x + 1, p.y, 0.f);
        ctx.commands().emplace<Velocity>(child, -1.f, 1.f, 0.f);
        ctx.commands().emplace<Health>(child, 20);
      }
    });
  });
  s.add_system("bounce", Access{}.write<Velocity>().read<Position>(), [](SystemContext& ctx) {
    ctx.view<Velocity, const Position>().each([](Velocity& v, const Position& p) {
      if (p.y > 100) v.y = -v.y;
    });
  });
  for (int frame = 0; frame < 60; ++frame) {
    s.run_frame(r, executor);
    r.advance_frame();
  }
  // Canonical hash: entities in index order, then components in a fixed order.
  std::map<Entity, std::tuple<float, float, int>> state;
  r.view<const Position, const Health>().each([&](Entity e, const Position& p, const Health& h) {
    state[e] = {p.x, p.y, h.value};
  });
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  for (const auto& [e, t] : state) {
    mix(e.index); mix(e.generation);
    mix(static_cast<std::uint64_t>(std::get<0>(t) * 16)); mix(static_cast<std::uint64_t>(std::get<1>(t) * 16));
    mix(static_cast<std::uint64_t>(std::get<2>(t)));
  }
  mix(r.alive());
  return h;
}

TEST(Scheduler, SerialAndThreadPoolRunsProduceIdenticalWorlds) {
  SerialExecutor serial;
  ThreadPoolExecutor pool(3);
  const std::uint64_t reference = simulate(serial);
  EXPECT_EQ(simulate(pool), reference);
  EXPECT_EQ(simulate(pool), reference);
}

}  // namespace
}  // namespace halogen::ecs
