// See decals.h.
#include "halogen/gameplay/decals.h"

#include <algorithm>
#include <vector>

#include "halogen/ecs/system_context.h"
#include "halogen/gameplay/components.h"

namespace halogen::gameplay {
namespace {

// Ages the decals and lists those to remove: expired ones, then the oldest beyond the cap.
template <class World>
std::vector<ecs::Entity> age_and_select(World& world, float dt, const DecalSettings& settings) {
  struct Live {
    float age;
    ecs::Entity e;
  };
  std::vector<Live> live;
  std::vector<ecs::Entity> remove;
  world.template view<const DecalComponent>().each([&](ecs::Entity e, const DecalComponent&) {
    DecalComponent& d = world.template write<DecalComponent>(e);
    d.age += dt;
    if (d.lifetime > 0.0f && d.age >= d.lifetime)
      remove.push_back(e);
    else
      live.push_back({d.age, e});
  });
  if (live.size() > settings.max_live) {
    const auto older = [](const Live& a, const Live& b) {
      if (a.age != b.age) return a.age > b.age;
      return a.e.index != b.e.index ? a.e.index < b.e.index : a.e.generation < b.e.generation;
    };
    const std::size_t excess = live.size() - settings.max_live;
    std::partial_sort(live.begin(), live.begin() + static_cast<std::ptrdiff_t>(excess), live.end(), older);
    for (std::size_t i = 0; i < excess; ++i) remove.push_back(live[i].e);
  }
  return remove;
}

}  // namespace

uint32_t update_decals(ecs::Registry& registry, float dt, DecalSettings settings) {
  const std::vector<ecs::Entity> remove = age_and_select(registry, dt, settings);
  for (ecs::Entity e : remove) registry.destroy(e);
  return static_cast<uint32_t>(remove.size());
}

void add_decal_system(ecs::Scheduler& scheduler, float tick_seconds, DecalSettings settings) {
  scheduler.add_system("decals", ecs::Access().write<DecalComponent>(), [tick_seconds, settings](ecs::SystemContext& ctx) {
    for (ecs::Entity e : age_and_select(ctx, tick_seconds, settings)) ctx.commands().destroy(e);
  });
}

}  // namespace halogen::gameplay
