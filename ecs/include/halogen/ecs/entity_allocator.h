// EntityAllocator: hands out generational entity ids and recycles slots. Owned by Registry;
// nothing else creates entities (CommandBuffer records placeholders and asks the registry).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "halogen/ecs/entity.h"

namespace halogen::ecs {

class EntityAllocator {
 public:
  // Generations use 31 bits; bit 31 of a stored generation marks a free slot so that valid()
  // needs one load and one compare.
  static constexpr std::uint32_t kMaxGeneration = 0x7fffffffu;
  static constexpr std::uint32_t kMaxIndex = 0xfffffffeu;

  // max_generation below the default exists so tests can reach slot retirement quickly.
  explicit EntityAllocator(std::uint32_t max_generation = kMaxGeneration);

  Entity create();
  // Precondition (checked): valid(e).
  void release(Entity e);

  bool valid(Entity e) const noexcept {
    return e.index < slots_.size() && (e.generation & kFreeBit) == 0 && e.generation != 0 &&
           slots_[e.index] == e.generation;
  }

  void reserve(std::size_t slots);

  std::size_t alive() const noexcept { return slots_.size() - free_.size() - retired_; }
  // Slots taken out of service because their generation would have wrapped.
  std::size_t retired() const noexcept { return retired_; }
  // Slots ever used (live, free or retired); entity indices are below this.
  std::size_t slot_count() const noexcept { return slots_.size(); }
  std::uint32_t max_generation() const noexcept { return max_generation_; }
  // The slot table (a live slot's generation, or a free one's next generation with bit 31 set)
  // and the free list in reuse order (last first): together they decide every future id, which
  // is what a replay's state hash needs of the allocator.
  std::span<const std::uint32_t> slot_table() const noexcept { return slots_; }
  std::span<const std::uint32_t> free_list() const noexcept { return free_; }

 private:
  static constexpr std::uint32_t kFreeBit = 0x80000000u;

  std::vector<std::uint32_t> slots_;  // live generation, or (next generation | kFreeBit)
  std::vector<std::uint32_t> free_;   // LIFO: reuse keeps the table dense and cache-warm
  std::size_t retired_ = 0;
  std::uint32_t max_generation_;
};

}  // namespace halogen::ecs
