// See transform_system.h.
#include "halogen/gameplay/transform_system.h"

#include "halogen/ecs/changed.h"
#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"

namespace halogen::gameplay {
namespace {

// Runs on a Registry (tests, tools) or a SystemContext (inside the scheduler): both offer
// view(), write() and tick().
template <class World>
void update(World& world) {
  const std::uint32_t tick = world.tick();
  // Moved this frame: last frame's matrix becomes prev_world.
  world.template view<const Transform, const WorldTransform>(ecs::changed<Transform>)
      .each([&](ecs::Entity e, const Transform& t, const WorldTransform&) {
        WorldTransform& w = world.template write<WorldTransform>(e);
        w.prev_world = w.world;
        w.world = to_matrix(t);
        w.moved_tick = tick;
      });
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

void update_world_transforms(ecs::Registry& registry) { update(registry); }

void add_transform_system(ecs::Scheduler& scheduler) {
  scheduler.add_system("update_world_transforms", ecs::Access().read<Transform>().write<WorldTransform>(),
                       [](ecs::SystemContext& ctx) { update(ctx); });
}

}  // namespace halogen::gameplay
