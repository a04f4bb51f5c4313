// Generational slot allocator; see entity_allocator.h.
#include "halogen/ecs/entity_allocator.h"

#include "halogen/ecs/check.h"

namespace halogen::ecs {

EntityAllocator::EntityAllocator(std::uint32_t max_generation) : max_generation_(max_generation) {
  HALOGEN_ECS_CHECK(max_generation >= 1 && max_generation <= kMaxGeneration,
                    "EntityAllocator: max_generation must be in [1, 2^31-1]");
}

Entity EntityAllocator::create() {
  if (!free_.empty()) {
    const std::uint32_t index = free_.back();
    free_.pop_back();
    const std::uint32_t generation = slots_[index] & ~kFreeBit;
    slots_[index] = generation;
    return Entity{index, generation};
  }
  HALOGEN_ECS_CHECK(slots_.size() <= kMaxIndex, "EntityAllocator: out of entity slots");
  const auto index = static_cast<std::uint32_t>(slots_.size());
  slots_.push_back(1);
  return Entity{index, 1};
}

void EntityAllocator::release(Entity e) {
  HALOGEN_ECS_CHECK(valid(e), "EntityAllocator::release of dead or stale " + to_string(e));
  if (e.generation >= max_generation_) {
    // The next generation would wrap (or exceed the configured limit) and could alias an id
    // still held somewhere; the slot leaves service for good instead.
    slots_[e.index] = kFreeBit;
    ++retired_;
    return;
  }
  slots_[e.index] = (e.generation + 1) | kFreeBit;
  free_.push_back(e.index);
}

void EntityAllocator::reserve(std::size_t slots) {
  slots_.reserve(slots);
  free_.reserve(slots);
}

}  // namespace halogen::ecs
