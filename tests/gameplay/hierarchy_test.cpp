// The transform hierarchy (label `gameplay`): a child follows its parent in the same update, in
// double, parents first whatever the creation order; a child of a destroyed parent becomes a root;
// loops are found before they are made.
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "halogen/ecs/registry.h"
#include "halogen/gameplay/components.h"
#include "halogen/gameplay/transform_system.h"

namespace halogen::gameplay {
namespace {

struct Tree {
  ecs::Registry r;
  ecs::Entity make(glm::dvec3 position, ecs::Entity parent = ecs::null_entity) {
    const ecs::Entity e = r.create();
    r.emplace<Transform>(e, Transform{position});
    r.emplace<WorldTransform>(e);
    if (!ecs::is_null(parent)) r.emplace<Parent>(e, Parent{parent});
    return e;
  }
  glm::dvec3 at(ecs::Entity e) const { return glm::dvec3(r.get<WorldTransform>(e).world[3]); }
  void frame() {
    update_world_transforms(r);
    r.advance_frame();
  }
};

TEST(Hierarchy, AGrandchildMadeBeforeItsParentsFollowsThemInTheSameUpdate) {
  Tree t;
  const ecs::Entity grandchild = t.r.create();  // first, so the lowest index: order is by depth
  const ecs::Entity root = t.make({10.0, 0.0, 0.0});
  const ecs::Entity child = t.make({0.0, 2.0, 0.0}, root);
  t.r.emplace<Transform>(grandchild, Transform{glm::dvec3(0.0, 0.0, -1.0)});
  t.r.emplace<WorldTransform>(grandchild);
  t.r.emplace<Parent>(grandchild, Parent{child});
  t.frame();
  EXPECT_EQ(t.at(child), glm::dvec3(10.0, 2.0, 0.0));
  EXPECT_EQ(t.at(grandchild), glm::dvec3(10.0, 2.0, -1.0));
  // The root turns 90 degrees about Y and moves: both follow, in this update.
  Transform moved{glm::dvec3(20.0, 0.0, 0.0)};
  moved.rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  t.r.write<Transform>(root) = moved;
  t.frame();
  const glm::dvec3 g = t.at(grandchild);  // (0, 2, -1) turned: -Z becomes -X
  EXPECT_NEAR(g.x, 19.0, 1e-6);
  EXPECT_NEAR(g.y, 2.0, 1e-6);
  EXPECT_NEAR(g.z, 0.0, 1e-6);
  const WorldTransform& w = t.r.get<WorldTransform>(grandchild);
  EXPECT_EQ(glm::dvec3(w.prev_world[3]), glm::dvec3(10.0, 2.0, -1.0));  // last frame's, for motion vectors
  // Nothing moves: the children are not rewritten, and stop reporting motion after a frame.
  const uint32_t moved_tick = w.moved_tick;
  t.frame();
  t.frame();
  EXPECT_EQ(t.r.get<WorldTransform>(grandchild).moved_tick, moved_tick);
  EXPECT_EQ(t.r.get<WorldTransform>(grandchild).prev_world, t.r.get<WorldTransform>(grandchild).world);
}

TEST(Hierarchy, ChildrenComposeInDoubleFarFromTheOrigin) {
  Tree t;
  const ecs::Entity root = t.make({1.0e8, 0.0, -3.0e7});
  const ecs::Entity child = t.make({0.001, 0.0, 0.0}, root);  // a millimetre
  t.frame();
  EXPECT_NEAR(t.at(child).x - 1.0e8, 0.001, 1e-7);  // a float would have rounded it to 8 m steps
}

TEST(Hierarchy, TheChildOfADestroyedParentBecomesARootAtItsNextMove) {
  Tree t;
  const ecs::Entity root = t.make({5.0, 0.0, 0.0});
  const ecs::Entity child = t.make({1.0, 0.0, 0.0}, root);
  t.frame();
  EXPECT_EQ(t.at(child), glm::dvec3(6.0, 0.0, 0.0));
  t.r.destroy(root);
  t.frame();
  EXPECT_EQ(t.at(child), glm::dvec3(6.0, 0.0, 0.0));  // stays where it was
  t.r.write<Transform>(child).position = glm::dvec3(2.0, 0.0, 0.0);
  t.frame();
  EXPECT_EQ(t.at(child), glm::dvec3(2.0, 0.0, 0.0));  // its Transform is now the world's
}

TEST(Hierarchy, WouldCycleFindsALoopThroughAnyNumberOfLinks) {
  Tree t;
  const ecs::Entity a = t.make({});
  const ecs::Entity b = t.make({}, a);
  const ecs::Entity c = t.make({}, b);
  EXPECT_TRUE(would_cycle(t.r, a, c));  // a under c: a -> c -> b -> a
  EXPECT_TRUE(would_cycle(t.r, a, a));
  EXPECT_FALSE(would_cycle(t.r, c, a));
  const ecs::Entity d = t.make({});
  EXPECT_FALSE(would_cycle(t.r, d, c));
}

}  // namespace
}  // namespace halogen::gameplay
