// Registry: component add/remove/get semantics, bad-input errors, and a randomized
// operation sequence checked against a std::map model.
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "halogen/ecs/registry.h"
#include "test_components.h"

namespace halogen::ecs {
namespace {

using test::A;
using test::B;
using test::C;
using test::Health;
using test::Position;

TEST(Registry, EmplacedComponentIsReadBack) {
  Registry r;
  const Entity e = r.create();
  r.emplace<Position>(e, 1.f, 2.f, 3.f);
  EXPECT_TRUE(r.has<Position>(e));
  EXPECT_FLOAT_EQ(r.get<Position>(e).y, 2.f);
  r.write<Position>(e).y = 5.f;
  EXPECT_FLOAT_EQ(r.get<Position>(e).y, 5.f);
  EXPECT_FALSE(r.has<Health>(e));
}

TEST(Registry, DestroyRemovesEveryComponent) {
  Registry r;
  const Entity e = r.create();
  const Entity keep = r.create();
  r.emplace<Position>(e);
  r.emplace<Health>(e, 7);
  r.emplace<Health>(keep, 9);
  r.destroy(e);
  EXPECT_EQ(r.size<Position>(), 0u);
  EXPECT_EQ(r.size<Health>(), 1u);
  EXPECT_EQ(r.get<Health>(keep).value, 9);
}

TEST(Registry, TryGetOnStaleIdReturnsNullEvenAfterSlotReuse) {
  Registry r;
  const Entity old = r.create();
  r.emplace<Health>(old, 1);
  r.destroy(old);
  const Entity reused = r.create();
  ASSERT_EQ(reused.index, old.index);
  r.emplace<Health>(reused, 2);
  EXPECT_EQ(r.try_get<Health>(old), nullptr);
  EXPECT_EQ(r.try_write<Health>(old), nullptr);
  EXPECT_FALSE(r.has<Health>(old));
  EXPECT_EQ(r.try_get<Health>(reused)->value, 2);
}

TEST(Registry, GetOnDeadEntityIsACheckedError) {
  Registry r;
  const Entity e = r.create();
  r.emplace<Health>(e, 1);
  r.destroy(e);
  EXPECT_ECS_CHECK_FAILS((void)r.get<Health>(e));
  EXPECT_ECS_CHECK_FAILS((void)r.write<Health>(e));
}

TEST(Registry, GetOfMissingComponentIsACheckedError) {
  Registry r;
  const Entity e = r.create();
  EXPECT_ECS_CHECK_FAILS((void)r.get<Health>(e));
}

TEST(Registry, StructuralChangesOnStaleIdsAreCheckedErrors) {
  Registry r;
  const Entity e = r.create();
  r.destroy(e);
  const Entity reused = r.create();
  EXPECT_ECS_CHECK_FAILS(r.emplace<Health>(e, 1));
  EXPECT_ECS_CHECK_FAILS(r.remove<Health>(e));
  EXPECT_ECS_CHECK_FAILS(r.destroy(e));
  // The slot's new occupant was not touched by any of it.
  EXPECT_TRUE(r.valid(reused));
  EXPECT_FALSE(r.has<Health>(reused));
}

TEST(Registry, DoubleEmplaceIsACheckedErrorButEmplaceOrReplaceReplaces) {
  Registry r;
  const Entity e = r.create();
  r.emplace<Health>(e, 1);
  EXPECT_ECS_CHECK_FAILS(r.emplace<Health>(e, 2));
  r.emplace_or_replace<Health>(e, 3);
  EXPECT_EQ(r.get<Health>(e).value, 3);
  EXPECT_EQ(r.size<Health>(), 1u);
}

#ifdef NDEBUG
TEST(Registry, ReleaseErrorMessageNamesTypeAndEntity) {
  Registry r;
  const Entity e = r.create();
  try {
    (void)r.get<Health>(e);
    FAIL() << "expected ecs::Error";
  } catch (const Error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("Health"), std::string::npos) << what;
    EXPECT_NE(what.find(to_string(e)), std::string::npos) << what;
  }
}
#endif

TEST(Registry, PoolsAreKeptInRegistrationOrder) {
  Registry r;
  r.pool<C>();
  const Entity e = r.create();
  r.emplace<A>(e);
  r.emplace<B>(e);
  ASSERT_EQ(r.pools().size(), 3u);
  EXPECT_EQ(r.pools()[0]->key(), component_key<C>());
  EXPECT_EQ(r.pools()[1]->key(), component_key<A>());
  EXPECT_EQ(r.pools()[2]->key(), component_key<B>());
  EXPECT_EQ(r.pools()[1]->name(), "halogen::ecs::test::A");
}

// Model: entity -> value of A, B, C (absent = nullopt).
using Model = std::map<Entity, std::array<std::optional<int>, 3>>;

template <class T>
void check_pool(const Registry& r, const Model& model, std::size_t k) {
  std::size_t expected = 0;
  for (const auto& [e, comps] : model) {
    ASSERT_TRUE(r.valid(e));
    if (comps[k]) {
      ++expected;
      ASSERT_TRUE(r.has<T>(e));
      ASSERT_EQ(r.get<T>(e).v, *comps[k]);
    } else {
      ASSERT_FALSE(r.has<T>(e));
      ASSERT_EQ(r.try_get<T>(e), nullptr);
    }
  }
  ASSERT_EQ(r.size<T>(), expected);
  // Packed arrays and sparse index agree.
  if (const auto* p = r.find_pool<T>()) {
    for (std::uint32_t i = 0; i < p->size(); ++i) ASSERT_EQ(p->index_of(p->entities()[i]), i);
  }
}

void run_random_ops(Registry& r, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Model model;
  std::vector<Entity> dead;
  auto pick = [&]() {
    auto it = model.begin();
    std::advance(it, static_cast<long>(rng() % model.size()));
    return it->first;
  };
  for (int step = 0; step < 6000; ++step) {
    const unsigned op = rng() % 10;
    if (model.empty() || op == 0) {
      model[r.create()] = {};
      continue;
    }
    const Entity e = pick();
    const std::size_t k = rng() % 3;
    const int value = static_cast<int>(rng() % 1000);
    auto& comps = model[e];
    switch (op) {
      case 1:
        r.destroy(e);
        model.erase(e);
        dead.push_back(e);
        break;
      case 2: case 3: case 4:  // add or replace
        if (k == 0) r.emplace_or_replace<A>(e, value);
        if (k == 1) r.emplace_or_replace<B>(e, value);
        if (k == 2) r.emplace_or_replace<C>(e, value);
        comps[k] = value;
        break;
      case 5: case 6: {  // remove
        bool removed = false;
        if (k == 0) removed = r.remove<A>(e);
        if (k == 1) removed = r.remove<B>(e);
        if (k == 2) removed = r.remove<C>(e);
        ASSERT_EQ(removed, comps[k].has_value());
        comps[k].reset();
        break;
      }
      default:  // write through
        if (comps[k]) {
          if (k == 0) r.write<A>(e).v = value;
          if (k == 1) r.write<B>(e).v = value;
          if (k == 2) r.write<C>(e).v = value;
          comps[k] = value;
        }
        break;
    }
    if (step % 500 == 0) {
      check_pool<A>(r, model, 0);
      check_pool<B>(r, model, 1);
      check_pool<C>(r, model, 2);
    }
  }
  check_pool<A>(r, model, 0);
  check_pool<B>(r, model, 1);
  check_pool<C>(r, model, 2);
  ASSERT_EQ(r.alive(), model.size());
  for (Entity e : dead) {
    ASSERT_FALSE(r.valid(e));
    ASSERT_EQ(r.try_get<A>(e), nullptr);
  }
}

TEST(Registry, RandomOperationsMatchStdMapModel) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    Registry r;
    run_random_ops(r, seed);
  }
}

TEST(Registry, RandomOperationsMatchModelWithFrequentSlotRetirement) {
  Registry r(RegistryConfig{.max_generation = 2});
  run_random_ops(r, 99);
  EXPECT_GT(r.entity_allocator().retired(), 0u);
}

}  // namespace
}  // namespace halogen::ecs
