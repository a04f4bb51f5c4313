// See transform_system.h.
#include "halogen/gameplay/transform_system.h"

#include <algorithm>
#include <memory>
#include <vector>

#include "halogen/ecs/changed.h"
#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"

namespace halogen::gameplay {
namespace {

// Runs on a Registry (tests, tools) or a SystemContext (inside the scheduler): both offer
// view(), write() and tick().
// A child whose parent exists (with a WorldTransform), and its depth below its root.
struct Child {
  ecs::Entity entity;
  ecs::Entity parent;
  uint32_t depth;
};

template <class World>
bool has_live_parent(const World& world, ecs::Entity e, ecs::Entity& parent) {
  const Parent* p = world.template try_get<Parent>(e);
  if (p == nullptr || ecs::is_null(p->entity) || !world.valid(p->entity) ||
      world.template try_get<WorldTransform>(p->entity) == nullptr)
    return false;
  parent = p->entity;
  return true;
}

template <class World>
void update(World& world, std::vector<Child>& children) {
  const std::uint32_t tick = world.tick();
  auto move = [&](ecs::Entity e, const glm::dmat4& m) {
    WorldTransform& w = world.template write<WorldTransform>(e);
    w.prev_world = w.world;  // last frame's matrix becomes prev_world
    w.world = m;
    w.moved_tick = tick;
  };
  // Roots whose Transform changed this frame.
  world.template view<const Transform, const WorldTransform>(ecs::changed<Transform>)
      .each([&](ecs::Entity e, const Transform& t, const WorldTransform&) {
        ecs::Entity parent;
        if (!has_live_parent(world, e, parent)) move(e, to_matrix(t));
      });
  // Children, parents first (by depth, then entity index: the same order every run): moved
  // when their own Transform changed or their parent moved this frame.
  children.clear();
  world.template view<const Parent, const Transform, const WorldTransform>().each(
      [&](ecs::Entity e, const Parent&, const Transform&, const WorldTransform&) {
        ecs::Entity parent;
        if (!has_live_parent(world, e, parent)) return;
        uint32_t depth = 1;
        for (ecs::Entity up = parent, next; depth < 256 && has_live_parent(world, up, next); up = next) ++depth;
        children.push_back({e, parent, depth});
      });
  std::sort(children.begin(), children.end(), [](const Child& a, const Child& b) {
    return a.depth != b.depth ? a.depth < b.depth : a.entity.index < b.entity.index;
  });
  for (const Child& c : children) {
    if (c.depth >= 256) continue;  // a loop: left where it is
    const WorldTransform& p = world.template get<WorldTransform>(c.parent);
    if (p.moved_tick != tick && !world.template changed<Transform>(c.entity)) continue;
    move(c.entity, p.world * to_matrix(world.template get<Transform>(c.entity)));
  }
  // Moved last frame but not this one: stop reporting motion. The equality test ends the
  // chain (this write itself counts as a change next frame, where prev already equals world).
  if (tick < 2) return;
  world.template view<const WorldTransform>(ecs::changed_since<WorldTransform>(tick - 2))
      .each([&](ecs::Entity e, const WorldTransform& w) {
        if (w.moved_tick == tick || w.prev_world == w.world) return;
        world.template write<WorldTransform>(e).prev_world = w.world;
      });
}

}  // namespace

void update_world_transforms(ecs::Registry& registry) {
  std::vector<Child> children;
  update(registry, children);
}

void add_transform_system(ecs::Scheduler& scheduler) {
  auto children = std::make_shared<std::vector<Child>>();  // kept: a steady frame allocates nothing
  scheduler.add_system("update_world_transforms",
                       ecs::Access().read<Transform>().read<Parent>().write<WorldTransform>(),
                       [children](ecs::SystemContext& ctx) { update(ctx, *children); });
}

}  // namespace halogen::gameplay
