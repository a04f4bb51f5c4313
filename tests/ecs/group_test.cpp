// Owning groups: aligned packed arrays maintained through every structural change.
#include <gtest/gtest.h>

#include <map>
#include <optional>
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

// The owning-group invariant: positions [0, size) of every owned pool hold the same entities,
// and those are exactly the entities having all owned components.
void expect_aligned(const Registry& r, std::size_t group_size) {
  const auto* a = r.find_pool<A>();
  const auto* b = r.find_pool<B>();
  for (std::size_t i = 0; i < group_size; ++i) ASSERT_EQ(a->entities()[i], b->entities()[i]);
  for (std::size_t i = group_size; i < a->size(); ++i) ASSERT_FALSE(b->contains(a->entities()[i]));
  for (std::size_t i = group_size; i < b->size(); ++i) ASSERT_FALSE(a->contains(b->entities()[i]));
}

TEST(Group, PullsInEntitiesThatExistedBeforeItWasCreated) {
  Registry r;
  std::set<Entity> both;
  for (int i = 0; i < 50; ++i) {
    const Entity e = r.create();
    if (i % 2) r.emplace<A>(e, i);
    if (i % 3) r.emplace<B>(e, i);
    if (i % 2 && i % 3) both.insert(e);
  }
  auto g = r.group<A, const B>();
  EXPECT_EQ(g.size(), both.size());
  std::set<Entity> seen;
  g.each([&](Entity e, A& a, const B& b) {
    seen.insert(e);
    EXPECT_EQ(a.v, b.v);
  });
  EXPECT_EQ(seen, both);
  expect_aligned(r, g.size());
}

TEST(Group, RandomOperationsKeepGroupAlignedAndMatchingTheModel) {
  Registry r;
  auto g = r.group<A, B>();
  std::mt19937 rng(2024);
  std::map<Entity, std::pair<std::optional<int>, std::optional<int>>> model;
  std::vector<Entity> live;
  for (int step = 0; step < 8000; ++step) {
    const unsigned op = rng() % 8;
    if (live.empty() || op == 0) {
      live.push_back(r.create());
      model[live.back()] = {};
      continue;
    }
    const std::size_t k = rng() % live.size();
    const Entity e = live[k];
    auto& m = model[e];
    switch (op) {
      case 1:
        r.destroy(e);
        model.erase(e);
        live[k] = live.back();
        live.pop_back();
        break;
      case 2: r.emplace_or_replace<A>(e, step); m.first = step; break;
      case 3: r.emplace_or_replace<B>(e, step); m.second = step; break;
      case 4: r.remove<A>(e); m.first.reset(); break;
      case 5: r.remove<B>(e); m.second.reset(); break;
      default:
        if (m.first) {
          r.write<A>(e).v = -step;
          m.first = -step;
        }
        break;
    }
    if (step % 400 == 0) expect_aligned(r, g.size());
  }
  expect_aligned(r, g.size());
  std::map<Entity, std::pair<int, int>> expected, seen;
  for (const auto& [e, m] : model) {
    if (m.first && m.second) expected[e] = {*m.first, *m.second};
  }
  g.each([&](Entity e, const A& a, const B& b) { seen[e] = {a.v, b.v}; });
  EXPECT_EQ(seen, expected);
  // A view over the same pools agrees with the group.
  std::map<Entity, std::pair<int, int>> via_view;
  r.view<const A, const B>().each([&](Entity e, const A& a, const B& b) { via_view[e] = {a.v, b.v}; });
  EXPECT_EQ(via_view, expected);
}

TEST(Group, SameTypesReturnTheSameGroup) {
  Registry r;
  const Entity e = r.create();
  r.emplace<A>(e);
  r.emplace<B>(e);
  auto g1 = r.group<A, B>();
  auto g2 = r.group<const B, A>();
  EXPECT_EQ(g1.size(), 1u);
  EXPECT_EQ(g2.size(), 1u);
}

TEST(Group, APoolCannotBeOwnedByTwoGroups) {
  Registry r;
  r.group<A, B>();
  EXPECT_ECS_CHECK_FAILS(r.group<B, C>());
}

}  // namespace
}  // namespace halogen::ecs
