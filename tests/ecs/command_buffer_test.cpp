// CommandBuffer: deferred structural changes, placeholders, dead targets, payload lifetime.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "halogen/ecs/command_buffer.h"
#include "halogen/ecs/registry.h"
#include "test_components.h"

namespace halogen::ecs {
namespace {

using test::A;
using test::B;
using test::Health;

TEST(CommandBuffer, RecordedChangesAreInvisibleUntilApplied) {
  Registry r;
  const Entity e = r.create();
  const Entity victim = r.create();
  CommandBuffer cb;
  cb.emplace<Health>(e, 10);
  cb.destroy(victim);
  EXPECT_FALSE(r.has<Health>(e));
  EXPECT_TRUE(r.valid(victim));
  const ApplyResult res = cb.apply(r);
  EXPECT_EQ(res.applied, 2u);
  EXPECT_EQ(r.get<Health>(e).value, 10);
  EXPECT_FALSE(r.valid(victim));
  EXPECT_TRUE(cb.empty());
}

TEST(CommandBuffer, PlaceholdersBecomeRealEntitiesInRecordingOrder) {
  Registry r;
  CommandBuffer cb;
  const Entity p0 = cb.create();
  const Entity p1 = cb.create();
  EXPECT_TRUE(CommandBuffer::is_placeholder(p0));
  EXPECT_FALSE(r.valid(p0));
  cb.emplace<A>(p1, 11);
  cb.emplace<A>(p0, 10);
  cb.emplace<B>(p0, 20);
  const ApplyResult res = cb.apply(r);
  ASSERT_EQ(res.created.size(), 2u);
  EXPECT_LT(res.created[0].index, res.created[1].index);
  EXPECT_EQ(r.get<A>(res.created[0]).v, 10);
  EXPECT_EQ(r.get<B>(res.created[0]).v, 20);
  EXPECT_EQ(r.get<A>(res.created[1]).v, 11);
  EXPECT_FALSE(r.has<B>(res.created[1]));
}

TEST(CommandBuffer, CommandsOnEntitiesDeadAtApplyAreSkippedAndCounted) {
  Registry r;
  const Entity e = r.create();
  CommandBuffer first, second;
  first.destroy(e);
  second.destroy(e);         // both systems decided to kill it
  second.emplace<A>(e, 1);   // and one wanted to tag it
  first.apply(r);
  const Entity reused = r.create();  // slot recycled before the second buffer applies
  ASSERT_EQ(reused.index, e.index);
  const ApplyResult res = second.apply(r);
  EXPECT_EQ(res.skipped, 2u);
  EXPECT_EQ(res.applied, 0u);
  EXPECT_TRUE(r.valid(reused));
  EXPECT_FALSE(r.has<A>(reused));
}

TEST(CommandBuffer, SplicedChunkBuffersApplyAsIfRecordedInChunkOrder) {
  Registry r;
  const Entity existing = r.create();
  CommandBuffer chunk0, chunk1, merged;
  const Entity a = chunk0.create();
  chunk0.emplace<A>(a, 100);
  const Entity b = chunk1.create();  // same placeholder number as `a` in its own buffer
  chunk1.emplace<A>(b, 200);
  chunk1.emplace<B>(existing, 7);
  merged.emplace<A>(existing, 1);
  merged.splice(std::move(chunk0));
  merged.splice(std::move(chunk1));
  EXPECT_TRUE(chunk0.empty());
  EXPECT_EQ(merged.size(), 6u);
  const ApplyResult res = merged.apply(r);
  ASSERT_EQ(res.created.size(), 2u);
  EXPECT_EQ(r.get<A>(res.created[0]).v, 100);
  EXPECT_EQ(r.get<A>(res.created[1]).v, 200);
  EXPECT_EQ(r.get<A>(existing).v, 1);
  EXPECT_EQ(r.get<B>(existing).v, 7);
}

TEST(CommandBuffer, LaterEmplaceOfTheSameComponentWins) {
  Registry r;
  const Entity e = r.create();
  CommandBuffer cb;
  cb.emplace<A>(e, 1);
  cb.emplace<A>(e, 2);
  cb.apply(r);
  EXPECT_EQ(r.get<A>(e).v, 2);
}

TEST(CommandBuffer, PlaceholderNotCreatedByThisBufferIsACheckedError) {
  Registry r;
  CommandBuffer other;
  other.create();
  const Entity foreign = other.create();  // placeholder #1 of another buffer
  CommandBuffer cb;
  cb.emplace<A>(foreign, 1);
  EXPECT_ECS_CHECK_FAILS(cb.apply(r));
}

struct Tracked {
  explicit Tracked(std::shared_ptr<int> c) : count(std::move(c)) { ++*count; }
  Tracked(Tracked&& o) noexcept : count(o.count) { ++*count; }
  Tracked& operator=(Tracked&& o) noexcept {
    // Both objects stay alive: the live count does not change.
    count = o.count;
    return *this;
  }
  ~Tracked() { --*count; }
  std::shared_ptr<int> count;
  std::string payload = std::string(64, 'x');  // forces a real heap allocation
};

TEST(CommandBuffer, RecordedPayloadsAreDestroyedWhetherAppliedOrDiscarded) {
  auto live = std::make_shared<int>(0);
  {
    Registry r;
    const Entity e = r.create();
    {
      CommandBuffer discarded;
      for (int i = 0; i < 1000; ++i) discarded.emplace<Tracked>(e, live);  // spans arena blocks
      EXPECT_EQ(*live, 1000);
    }
    EXPECT_EQ(*live, 0);
    CommandBuffer applied, spliced;
    applied.emplace<Tracked>(e, live);
    for (int i = 0; i < 300; ++i) spliced.emplace<Tracked>(e, live);
    applied.splice(std::move(spliced));
    EXPECT_EQ(*live, 301);
    applied.apply(r);
    EXPECT_EQ(*live, 1);  // only the one in the registry
  }
  EXPECT_EQ(*live, 0);
}

TEST(CommandBuffer, RandomRecordedSequenceEqualsDirectApplication) {
  std::mt19937 rng(77);
  Registry direct, deferred;
  std::vector<Entity> live;  // identical ids in both registries
  for (int i = 0; i < 200; ++i) {
    live.push_back(direct.create());
    ASSERT_EQ(deferred.create(), live.back());
  }
  for (int round = 0; round < 20; ++round) {
    CommandBuffer cb;
    for (int k = 0; k < 100; ++k) {
      const Entity e = live[rng() % live.size()];
      const int v = static_cast<int>(rng() % 100);
      switch (rng() % 4) {
        case 0: cb.emplace<A>(e, v); direct.emplace_or_replace<A>(e, v); break;
        case 1: cb.emplace<B>(e, v); direct.emplace_or_replace<B>(e, v); break;
        case 2: cb.remove<A>(e); direct.remove<A>(e); break;
        default: cb.remove<B>(e); direct.remove<B>(e); break;
      }
    }
    cb.apply(deferred);
    for (Entity e : live) {
      ASSERT_EQ(direct.has<A>(e), deferred.has<A>(e));
      ASSERT_EQ(direct.has<B>(e), deferred.has<B>(e));
      if (direct.has<A>(e)) {
        ASSERT_EQ(direct.get<A>(e).v, deferred.get<A>(e).v);
      }
      if (direct.has<B>(e)) {
        ASSERT_EQ(direct.get<B>(e).v, deferred.get<B>(e).v);
      }
    }
    // Same operations in the same order: same packed order too.
    ASSERT_TRUE(std::equal(direct.find_pool<A>()->entities().begin(), direct.find_pool<A>()->entities().end(),
                           deferred.find_pool<A>()->entities().begin(), deferred.find_pool<A>()->entities().end()));
  }
}

}  // namespace
}  // namespace halogen::ecs
