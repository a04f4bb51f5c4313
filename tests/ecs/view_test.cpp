// Views: exact membership, smallest-pool driving, deterministic packed order.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <vector>

#include "halogen/ecs/registry.h"
#include "test_components.h"

namespace halogen::ecs {
namespace {

using test::A;
using test::B;
using test::C;
using test::Position;
using test::Velocity;

TEST(View, VisitsExactlyTheEntitiesThatHaveAllComponents) {
  Registry r;
  std::mt19937 rng(7);
  std::set<Entity> with_ab, with_abc;
  for (int i = 0; i < 3000; ++i) {
    const Entity e = r.create();
    const bool a = rng() % 2, b = rng() % 3 != 0, c = rng() % 4 == 0;
    if (a) r.emplace<A>(e, i);
    if (b) r.emplace<B>(e, -i);
    if (c) r.emplace<C>(e, 2 * i);
    if (a && b) with_ab.insert(e);
    if (a && b && c) with_abc.insert(e);
    if (rng() % 5 == 0) {  // churn so packed orders diverge from creation order
      r.destroy(e);
      with_ab.erase(e);
      with_abc.erase(e);
    }
  }
  std::set<Entity> seen_ab;
  r.view<const A, const B>().each([&](Entity e, const A& a, const B& b) {
    EXPECT_TRUE(seen_ab.insert(e).second);
    EXPECT_EQ(a.v, -b.v);
    EXPECT_EQ(a.v, r.get<A>(e).v);
  });
  EXPECT_EQ(seen_ab, with_ab);
  std::set<Entity> seen_abc;
  r.view<const A, const B, const C>().each([&](Entity e, const A& a, const B&, const C& c) {
    seen_abc.insert(e);
    EXPECT_EQ(c.v, 2 * a.v);
  });
  EXPECT_EQ(seen_abc, with_abc);
}

TEST(View, MostlyAlignedPoolsGiveTheSameResultAsTheModel) {
  // Pools filled in lockstep take the view's aligned-block fast path; a few perturbations
  // leave some blocks aligned and some not. Both paths must agree with the model.
  Registry r;
  std::map<Entity, std::pair<int, int>> model;
  std::vector<Entity> es;
  for (int i = 0; i < 1000; ++i) {
    es.push_back(r.create());
    r.emplace<A>(es.back(), i);
    r.emplace<B>(es.back(), 10 * i);
    model[es.back()] = {i, 10 * i};
  }
  for (int i : {5, 300, 301, 777}) {
    r.remove<B>(es[static_cast<std::size_t>(i)]);
    model.erase(es[static_cast<std::size_t>(i)]);
  }
  r.emplace<B>(es[300], -1);
  model[es[300]] = {300, -1};
  r.destroy(es[900]);
  model.erase(es[900]);
  std::map<Entity, std::pair<int, int>> seen;
  r.view<A, const B>().each([&](Entity e, A& a, const B& b) {
    EXPECT_TRUE(seen.emplace(e, std::make_pair(a.v, b.v)).second);
    a.v += 1;
  });
  EXPECT_EQ(seen, model);
  for (const auto& [e, v] : model) EXPECT_EQ(r.get<A>(e).v, v.first + 1);
  EXPECT_EQ(r.get<A>(es[5]).v, 5);  // not in the view: untouched
}

TEST(View, IsDrivenByTheSmallestPoolInItsPackedOrder) {
  Registry r;
  std::vector<Entity> es;
  for (int i = 0; i < 100; ++i) {
    es.push_back(r.create());
    r.emplace<A>(es.back(), i);
  }
  // B added in an order unlike A's.
  const std::vector<int> order{57, 3, 99, 20};
  for (int i : order) r.emplace<B>(es[static_cast<std::size_t>(i)], i);
  std::vector<int> visited;
  r.view<const A, const B>().each([&](const A& a, const B&) { visited.push_back(a.v); });
  EXPECT_EQ(visited, order);
  EXPECT_EQ((r.view<const A, const B>().size_hint()), order.size());
}

TEST(View, MutableComponentsAreWrittenInPlace) {
  Registry r;
  for (int i = 0; i < 10; ++i) {
    const Entity e = r.create();
    r.emplace<Position>(e, float(i), 0.f, 0.f);
    r.emplace<Velocity>(e, 1.f, 2.f, 3.f);
  }
  r.view<Position, const Velocity>().each([](Position& p, const Velocity& v) {
    p.x += v.x;
    p.y += v.y;
  });
  float sum = 0;
  r.view<const Position>().each([&](const Position& p) {
    EXPECT_FLOAT_EQ(p.y, 2.f);
    sum += p.x;
  });
  EXPECT_FLOAT_EQ(sum, 45.f + 10.f);
}

std::vector<Entity> scripted_view_order(std::uint32_t seed) {
  Registry r;
  std::mt19937 rng(seed);
  std::vector<Entity> live;
  for (int step = 0; step < 4000; ++step) {
    const unsigned op = rng() % 6;
    if (live.empty() || op == 0) {
      live.push_back(r.create());
    } else {
      const std::size_t k = rng() % live.size();
      const Entity e = live[k];
      if (op == 1) {
        r.destroy(e);
        live[k] = live.back();
        live.pop_back();
      } else if (op == 2) {
        r.emplace_or_replace<A>(e, step);
      } else if (op == 3) {
        r.emplace_or_replace<B>(e, step);
      } else if (op == 4) {
        r.remove<A>(e);
      }
    }
  }
  std::vector<Entity> order;
  r.view<const A, const B>().each([&](Entity e, const A&, const B&) { order.push_back(e); });
  return order;
}

TEST(View, IterationOrderDependsOnlyOnTheOperationSequence) {
  const auto first = scripted_view_order(42);
  const auto second = scripted_view_order(42);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, second);
  EXPECT_NE(first, scripted_view_order(43));
}

TEST(View, ConstRegistryGivesReadOnlyViews) {
  Registry r;
  const Entity e = r.create();
  r.emplace<A>(e, 5);
  const Registry& cr = r;
  int seen = 0;
  cr.view<const A>().each([&](const A& a) { seen = a.v; });
  EXPECT_EQ(seen, 5);
}

TEST(View, ViewOfATypeWithoutPoolIsEmptyAndRegistersNothing) {
  Registry r;
  const Entity e = r.create();
  r.emplace<A>(e, 1);
  int visits = 0;
  r.existing_view<const A, const C>().each([&](const A&, const C&) { ++visits; });
  EXPECT_EQ(visits, 0);
  EXPECT_EQ(r.find_pool<C>(), nullptr);
  EXPECT_EQ(r.pools().size(), 1u);
}

TEST(View, GetOfAnEntityOutsideTheViewIsACheckedError) {
  Registry r;
  const Entity in = r.create();
  const Entity out = r.create();
  r.emplace<A>(in, 1);
  auto v = r.view<const A>();
  EXPECT_EQ(v.get<A>(in).v, 1);
  EXPECT_TRUE(v.contains(in));
  EXPECT_FALSE(v.contains(out));
  EXPECT_ECS_CHECK_FAILS((void)v.get<A>(out));
}

}  // namespace
}  // namespace halogen::ecs
