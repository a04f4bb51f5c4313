// Change detection: which components were written this frame, as seen by changed<T>.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "halogen/ecs/registry.h"
#include "test_components.h"

namespace halogen::ecs {
namespace {

using test::A;
using test::B;
using test::Position;
using test::Velocity;

std::set<Entity> changed_a(Registry& r) {
  std::set<Entity> out;
  r.view<const A>(changed<A>).each([&](Entity e, const A&) { out.insert(e); });
  return out;
}

struct World {
  Registry r;
  std::vector<Entity> es;
  explicit World(int n) {
    for (int i = 0; i < n; ++i) {
      es.push_back(r.create());
      r.emplace<A>(es.back(), i);
      r.emplace<B>(es.back(), i);
    }
    r.advance_frame();
  }
};

TEST(ChangeDetection, EmplaceCountsAsWrittenAndAdvanceFrameClearsIt) {
  Registry r;
  const Entity e = r.create();
  r.emplace<A>(e, 1);
  EXPECT_TRUE(r.changed<A>(e));
  EXPECT_EQ(changed_a(r), std::set<Entity>{e});
  r.advance_frame();
  EXPECT_FALSE(r.changed<A>(e));
  EXPECT_TRUE(changed_a(r).empty());
  EXPECT_FALSE(r.any_changed<A>());
}

TEST(ChangeDetection, ReadsDoNotMarkAndWritesMarkOnlyTheirEntity) {
  World w(10);
  (void)w.r.get<A>(w.es[3]);
  (void)w.r.try_get<A>(w.es[4]);
  w.r.view<const A>().each([](const A&) {});
  EXPECT_TRUE(changed_a(w.r).empty());
  EXPECT_FALSE(w.r.any_changed<A>());
  w.r.write<A>(w.es[5]).v = 50;
  EXPECT_EQ(changed_a(w.r), std::set<Entity>{w.es[5]});
  EXPECT_TRUE(w.r.any_changed<A>());
  EXPECT_FALSE(w.r.any_changed<B>());
}

TEST(ChangeDetection, ChangedFilterVisitsExactlyTheWrittenEntitiesOverManyFrames) {
  World w(500);
  std::mt19937 rng(5);
  for (int frame = 0; frame < 20; ++frame) {
    std::set<Entity> written;
    for (int k = 0; k < 40; ++k) {
      const Entity e = w.es[rng() % w.es.size()];
      if (rng() % 2) {
        w.r.write<A>(e).v += 1;
      } else {
        *w.r.try_write<A>(e) = A{k};
      }
      written.insert(e);
    }
    ASSERT_EQ(changed_a(w.r), written) << "frame " << frame;
    // Filter on another type than the one iterated, driving from B's pool.
    std::set<Entity> via_b;
    w.r.view<const B>(changed<A>).each([&](Entity e, const B&) { via_b.insert(e); });
    ASSERT_EQ(via_b, written);
    w.r.advance_frame();
  }
}

TEST(ChangeDetection, MutableViewMarksEveryVisitedComponentAndConstViewNone) {
  World w(100);
  w.r.remove<B>(w.es[0]);
  w.r.advance_frame();
  w.r.view<A, const B>().each([](A& a, const B&) { a.v += 1; });
  std::set<Entity> expected(w.es.begin() + 1, w.es.end());
  EXPECT_EQ(changed_a(w.r), expected);
  EXPECT_FALSE(w.r.any_changed<B>());
  w.r.advance_frame();
  w.r.view<const A, const B>().each([](const A&, const B&) {});
  EXPECT_TRUE(changed_a(w.r).empty());
}

TEST(ChangeDetection, GroupMarksItsWriteComponentsOnly) {
  World w(64);
  auto g = w.r.group<A, const B>();
  w.r.advance_frame();  // the handle stays usable across frames
  g.each([](A& a, const B& b) { a.v = b.v * 2; });
  EXPECT_EQ(changed_a(w.r).size(), 64u);
  EXPECT_FALSE(w.r.any_changed<B>());
}

TEST(ChangeDetection, MarkFollowsTheComponentWhenSwapRemoveMovesIt) {
  World w(8);
  w.r.write<A>(w.es[7]);  // last in A's packed array
  w.r.remove<A>(w.es[0]);  // moves es[7] into position 0
  EXPECT_EQ(w.r.find_pool<A>()->entities()[0], w.es[7]);
  EXPECT_EQ(changed_a(w.r), std::set<Entity>{w.es[7]});
  EXPECT_TRUE(w.r.changed<A>(w.es[7]));
  EXPECT_FALSE(w.r.changed<A>(w.es[1]));
}

TEST(ChangeDetection, ChangedSinceSeesWritesFromEarlierFrames) {
  World w(10);
  const std::uint32_t last_seen = w.r.tick();
  w.r.advance_frame();
  w.r.write<A>(w.es[1]);
  w.r.advance_frame();
  w.r.write<A>(w.es[2]);
  w.r.advance_frame();
  std::set<Entity> since;
  w.r.view<const A>(changed_since<A>(last_seen)).each([&](Entity e, const A&) { since.insert(e); });
  EXPECT_EQ(since, (std::set<Entity>{w.es[1], w.es[2]}));
  EXPECT_TRUE(changed_a(w.r).empty());
}

TEST(ChangeDetection, TickWrapAroundForgetsOldWritesAndKeepsWorking) {
  Registry r(RegistryConfig{.first_tick = ~0u - 3});
  const Entity e = r.create();
  const Entity f = r.create();
  r.emplace<A>(e);
  r.emplace<A>(f);
  for (int i = 0; i < 2; ++i) r.advance_frame();
  r.write<A>(e);  // written in the last frame before the wrap
  EXPECT_EQ(changed_a(r), std::set<Entity>{e});
  r.advance_frame();  // wraps
  EXPECT_EQ(r.tick(), 1u);
  EXPECT_TRUE(changed_a(r).empty()) << "a pre-wrap write must not look new";
  r.write<A>(f);
  EXPECT_EQ(changed_a(r), std::set<Entity>{f});
  r.advance_frame();
  EXPECT_TRUE(changed_a(r).empty());
}

TEST(ChangeDetection, ChangedFilterOnATypeWithoutPoolIsEmpty) {
  Registry r;
  const Entity e = r.create();
  r.emplace<A>(e);
  int visits = 0;
  r.existing_view<const A>(changed<Velocity>).each([&](const A&) { ++visits; });
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace halogen::ecs
