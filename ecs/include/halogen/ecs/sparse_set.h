// SparseSet: the type-erased half of a component pool, EnTT style. Maps entity index -> position
// in a packed array through a paged sparse array, and keeps per-position change ticks. Pool<T>
// adds the component payload; Registry, View, Group and GroupState work on this base.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "halogen/ecs/component_key.h"
#include "halogen/ecs/entity.h"

namespace halogen::ecs {

class GroupState;

class SparseSet {
 public:
  static constexpr std::uint32_t kNull = ~0u;
  // 4096 slots (16 KiB) per page: entity indices are dense, so pages fill up, and an unused
  // range of indices costs one null pointer instead of 16 KiB.
  static constexpr std::uint32_t kPageBits = 12;
  static constexpr std::uint32_t kPageSize = 1u << kPageBits;

  SparseSet(ComponentKey key, std::string_view name) : key_(key), name_(name) {}
  virtual ~SparseSet();
  SparseSet(const SparseSet&) = delete;
  SparseSet& operator=(const SparseSet&) = delete;

  ComponentKey key() const noexcept { return key_; }
  std::string_view name() const noexcept { return name_; }
  std::size_t size() const noexcept { return dense_.size(); }
  bool empty() const noexcept { return dense_.empty(); }

  // Packed position of whatever live entity occupies `entity_index`, or kNull. Only meaningful
  // for an index taken from a live entity: pools hold live entities only, so a non-null answer
  // then names that very entity and the generation compare can be skipped (views rely on it).
  std::uint32_t slot(std::uint32_t entity_index) const noexcept {
    const std::uint32_t page = entity_index >> kPageBits;
    if (page >= pages_.size() || !pages_[page]) return kNull;
    return pages_[page][entity_index & (kPageSize - 1)];
  }

  // Raw sparse pages for hot loops (View hoists them out of its inner loop).
  const std::unique_ptr<std::uint32_t[]>* pages_data() const noexcept { return pages_.data(); }
  std::size_t page_count() const noexcept { return pages_.size(); }

  // Packed position of `e` or kNull; safe for stale and null ids.
  std::uint32_t index_of(Entity e) const noexcept {
    const std::uint32_t i = slot(e.index);
    return (i != kNull && dense_[i] == e) ? i : kNull;
  }
  bool contains(Entity e) const noexcept { return index_of(e) != kNull; }

  // Entities in packed order: the iteration order of views, which depends only on the
  // sequence of operations applied to this pool.
  std::span<const Entity> entities() const noexcept { return dense_; }

  // Tick of the frame in which the component at packed position i was last written.
  std::span<const std::uint32_t> changed_ticks() const noexcept { return ticks_; }
  std::uint32_t* changed_ticks_data() noexcept { return ticks_.data(); }
  // Latest tick of any write to this pool: lets extraction skip a whole pool in O(1).
  // Conservative: stays set if the written component is removed afterwards.
  std::uint32_t last_write_tick() const noexcept { return last_write_; }
  void note_write(std::uint32_t tick) noexcept { last_write_ = tick; }
  void mark_changed(std::uint32_t position, std::uint32_t tick) noexcept {
    ticks_[position] = tick;
    last_write_ = tick;
  }

  // Swap-and-pop removal; returns false if `e` is not in the pool. Breaks packed order for the
  // moved element only; does not know about groups (Registry informs the owner first).
  bool remove(Entity e);
  // Exchanges packed positions i and j (entity, tick and payload). Used by owning groups.
  void swap_positions(std::uint32_t i, std::uint32_t j);

  GroupState* owner() const noexcept { return owner_; }
  void set_owner(GroupState* owner) noexcept { owner_ = owner; }

  // Tick counter wrapped: forget all change history.
  void reset_ticks() noexcept;

 protected:
  // Appends `e` at the end of the packed array; the payload must already have been appended.
  std::uint32_t push_entity(Entity e, std::uint32_t tick);
  void reserve_entities(std::size_t n);

  virtual void swap_payload(std::uint32_t i, std::uint32_t j) = 0;
  // Moves the last payload into position i (unless i is last) and drops the last one.
  virtual void move_last_payload_to(std::uint32_t i) = 0;

 private:
  std::uint32_t& sparse_ref(std::uint32_t entity_index);

  std::vector<std::unique_ptr<std::uint32_t[]>> pages_;
  std::vector<Entity> dense_;
  std::vector<std::uint32_t> ticks_;
  ComponentKey key_;
  std::string_view name_;
  GroupState* owner_ = nullptr;
  std::uint32_t last_write_ = 0;
};

}  // namespace halogen::ecs
