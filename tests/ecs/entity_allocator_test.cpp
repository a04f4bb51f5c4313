// Generational ids: validity, recycling, retirement instead of wrap-around.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <vector>

#include "halogen/ecs/entity_allocator.h"
#include "test_components.h"

namespace halogen::ecs {
namespace {

TEST(EntityAllocator, CreatedEntitiesAreValidAndDistinct) {
  EntityAllocator alloc;
  std::set<Entity> seen;
  for (int i = 0; i < 1000; ++i) {
    const Entity e = alloc.create();
    EXPECT_TRUE(alloc.valid(e));
    EXPECT_NE(e.generation, 0u);
    EXPECT_TRUE(seen.insert(e).second);
  }
  EXPECT_EQ(alloc.alive(), 1000u);
}

TEST(EntityAllocator, NullAndPlaceholderIdsAreNeverValid) {
  EntityAllocator alloc;
  const Entity e = alloc.create();
  EXPECT_FALSE(alloc.valid(null_entity));
  EXPECT_FALSE(alloc.valid(Entity{e.index, 0}));
  EXPECT_FALSE(alloc.valid(Entity{e.index, e.generation | 0x80000000u}));
  EXPECT_FALSE(alloc.valid(Entity{e.index + 1, 1}));
}

TEST(EntityAllocator, ReleasedIdStaysInvalidAfterItsSlotIsReused) {
  EntityAllocator alloc;
  const Entity first = alloc.create();
  alloc.release(first);
  EXPECT_FALSE(alloc.valid(first));
  const Entity second = alloc.create();
  EXPECT_EQ(second.index, first.index);
  EXPECT_NE(second.generation, first.generation);
  EXPECT_FALSE(alloc.valid(first));
  EXPECT_TRUE(alloc.valid(second));
}

TEST(EntityAllocator, ReleasingADeadIdIsACheckedError) {
  EntityAllocator alloc;
  const Entity e = alloc.create();
  alloc.release(e);
  EXPECT_ECS_CHECK_FAILS(alloc.release(e));
}

TEST(EntityAllocator, SlotIsRetiredInsteadOfWrappingItsGeneration) {
  EntityAllocator alloc(/*max_generation=*/3);
  std::vector<Entity> history;
  Entity e = alloc.create();
  for (int i = 0; i < 3; ++i) {
    history.push_back(e);
    alloc.release(e);
    if (i < 2) {
      e = alloc.create();
      EXPECT_EQ(e.index, history.front().index);
    }
  }
  EXPECT_EQ(alloc.retired(), 1u);
  // The slot is out of service: the next entity gets a fresh slot, and no old id revives.
  const Entity fresh = alloc.create();
  EXPECT_NE(fresh.index, history.front().index);
  for (Entity old : history) EXPECT_FALSE(alloc.valid(old));
  EXPECT_EQ(alloc.alive(), 1u);
}

TEST(EntityAllocator, RandomCreateReleaseNeverAliasesAnOldId) {
  // Small generation limit so retirement happens many times during the run.
  EntityAllocator alloc(/*max_generation=*/5);
  std::mt19937 rng(1234);
  std::vector<Entity> live;
  std::set<Entity> ever;
  std::vector<Entity> dead;
  for (int step = 0; step < 20000; ++step) {
    if (live.empty() || rng() % 2 == 0) {
      const Entity e = alloc.create();
      ASSERT_TRUE(ever.insert(e).second) << "id handed out twice: " << to_string(e);
      live.push_back(e);
    } else {
      const std::size_t k = rng() % live.size();
      alloc.release(live[k]);
      dead.push_back(live[k]);
      live[k] = live.back();
      live.pop_back();
    }
  }
  for (Entity e : live) EXPECT_TRUE(alloc.valid(e));
  for (Entity e : dead) EXPECT_FALSE(alloc.valid(e));
  EXPECT_EQ(alloc.alive(), live.size());
  EXPECT_GT(alloc.retired(), 0u);
}

}  // namespace
}  // namespace halogen::ecs
