// Registry: the world. Owns the entity allocator, one pool per component type (in
// registration order), the owning groups and the frame tick used by change detection.
// One per simulation (game world, editor preview, replay verifier); no globals.
//
// Thread safety: structural changes (create, destroy, emplace, remove, first use of a type)
// are single-threaded. Reads, and writes to distinct component types, may run concurrently;
// that is what the Scheduler arranges. Parallel systems record structural changes in a
// CommandBuffer that is applied at a sync point.
//
// Errors: operations on a dead or stale entity, or get/write of a missing component, fail
// HALOGEN_ECS_CHECK (abort in debug, throw ecs::Error in release). try_get/try_write/has never
// fail: they answer nullptr/false.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "halogen/ecs/changed.h"
#include "halogen/ecs/check.h"
#include "halogen/ecs/entity_allocator.h"
#include "halogen/ecs/group.h"
#include "halogen/ecs/group_state.h"
#include "halogen/ecs/pool.h"
#include "halogen/ecs/view.h"

namespace halogen::ecs {

struct RegistryConfig {
  // Recycling a slot this many times retires it (see EntityAllocator).
  std::uint32_t max_generation = EntityAllocator::kMaxGeneration;
  // First frame tick. Only tests change it, to reach the tick wrap-around quickly.
  std::uint32_t first_tick = 1;
};

class Registry {
 public:
  explicit Registry(RegistryConfig config = {});
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // --- entities -----------------------------------------------------------------------------
  Entity create() { return entities_.create(); }
  void create(std::span<Entity> out);
  // Removes every component, then frees the id. Checked: e must be valid.
  void destroy(Entity e);
  bool valid(Entity e) const noexcept { return entities_.valid(e); }
  std::size_t alive() const noexcept { return entities_.alive(); }
  const EntityAllocator& entity_allocator() const noexcept { return entities_; }
  void reserve_entities(std::size_t n) { entities_.reserve(n); }

  // --- components ---------------------------------------------------------------------------
  // Registers T now (pool order = registration order); first use registers implicitly.
  template <class T>
  Pool<T>& pool() {
    static_assert(std::is_same_v<T, std::remove_cv_t<T>>, "pool<T>: T must not be const");
    if (SparseSet* found = find_set(component_key<T>())) return static_cast<Pool<T>&>(*found);
    return static_cast<Pool<T>&>(add_pool(std::make_unique<Pool<T>>()));
  }
  template <class T>
  const Pool<std::remove_cv_t<T>>* find_pool() const noexcept {
    return static_cast<const Pool<std::remove_cv_t<T>>*>(find_set(component_key<T>()));
  }

  // Checked: e valid and without T.
  template <class T, class... Args>
  T& emplace(Entity e, Args&&... args) {
    Pool<T>& p = pool<T>();
    HALOGEN_ECS_CHECK(valid(e), describe("emplace", component_name<T>(), e, "is dead or stale"));
    HALOGEN_ECS_CHECK(!p.contains(e), describe("emplace", component_name<T>(), e, "already has it"));
    p.emplace(e, tick_, std::forward<Args>(args)...);
    if (p.owner() != nullptr) p.owner()->on_emplace(e);
    return p.data()[p.index_of(e)];  // the group may have moved it
  }

  // Checked: e valid. Replacing counts as a write.
  template <class T, class... Args>
  T& emplace_or_replace(Entity e, Args&&... args) {
    Pool<T>& p = pool<T>();
    HALOGEN_ECS_CHECK(valid(e), describe("emplace_or_replace", component_name<T>(), e, "is dead or stale"));
    const std::uint32_t i = p.index_of(e);
    if (i == SparseSet::kNull) return emplace<T>(e, std::forward<Args>(args)...);
    p.data()[i] = make_component<T>(std::forward<Args>(args)...);
    p.mark_changed(i, tick_);
    return p.data()[i];
  }

  // Returns whether e had T. Checked: e valid (a stale id here is a bug, not a no-op).
  template <class T>
  bool remove(Entity e) {
    HALOGEN_ECS_CHECK(valid(e), describe("remove", component_name<T>(), e, "is dead or stale"));
    SparseSet* p = find_set(component_key<T>());
    if (p == nullptr || !p->contains(e)) return false;
    if (p->owner() != nullptr) p->owner()->on_remove(e);
    return p->remove(e);
  }

  // False for dead/stale ids and missing components; never fails.
  template <class T>
  bool has(Entity e) const noexcept {
    const SparseSet* p = find_set(component_key<T>());
    return p != nullptr && p->contains(e);  // pools hold live entities only
  }

  template <class T>
  const T* try_get(Entity e) const noexcept {
    const auto* p = find_pool<T>();
    return p == nullptr ? nullptr : p->try_get(e);
  }
  // Marks the component changed when found.
  template <class T>
  T* try_write(Entity e) noexcept {
    auto* p = static_cast<Pool<T>*>(find_set(component_key<T>()));
    if (p == nullptr) return nullptr;
    const std::uint32_t i = p->index_of(e);
    if (i == SparseSet::kNull) return nullptr;
    p->mark_changed(i, tick_);
    return &p->data()[i];
  }

  // Read access. Checked: e valid and has T.
  template <class T>
  const T& get(Entity e) const {
    const T* c = try_get<T>(e);
    if (c == nullptr) [[unlikely]] fail_access("get", component_name<T>(), e);
    return *c;
  }
  // Write access: the only way to get a mutable reference outside views/groups, so that every
  // write is seen by changed<T>. Checked like get.
  template <class T>
  T& write(Entity e) {
    T* c = try_write<T>(e);
    if (c == nullptr) [[unlikely]] fail_access("write", component_name<T>(), e);
    return *c;
  }

  // Whether e's T was written in the current frame (false if e lacks T).
  template <class T>
  bool changed(Entity e) const noexcept {
    const SparseSet* p = find_set(component_key<T>());
    if (p == nullptr) return false;
    const std::uint32_t i = p->index_of(e);
    return i != SparseSet::kNull && p->changed_ticks()[i] == tick_;
  }
  // O(1): whether any T was written this frame (conservative, see last_write_tick).
  template <class T>
  bool any_changed() const noexcept {
    const SparseSet* p = find_set(component_key<T>());
    return p != nullptr && p->last_write_tick() == tick_;
  }

  template <class T>
  std::size_t size() const noexcept {
    const SparseSet* p = find_set(component_key<T>());
    return p == nullptr ? 0 : p->size();
  }

  // --- iteration ----------------------------------------------------------------------------
  // Registers missing types. Filters: changed<T>, changed_since<T>(tick).
  template <class... Ts, class... Filters>
  View<Ts...> view(Filters... filters) {
    (pool<std::remove_const_t<Ts>>(), ...);
    return existing_view<Ts...>(filters...);
  }
  // Never registers anything: safe from parallel systems. A type without a pool gives an
  // empty view.
  template <class... Ts, class... Filters>
  View<Ts...> existing_view(Filters... filters) {
    const std::array<ChangeFilter, sizeof...(Filters)> resolved{resolve(filters)...};
    return View<Ts...>(pools_of<Ts...>(), resolved, tick_);
  }
  // Read-only views of a const registry.
  template <class... Ts, class... Filters>
  View<Ts...> view(Filters... filters) const {
    static_assert((std::is_const_v<Ts> && ...), "a const Registry only gives views of const T");
    return const_cast<Registry*>(this)->existing_view<Ts...>(filters...);
  }

  // Owning group over Ts (2 or more): registers the types, reorders their pools so that
  // matching entities are aligned at the front, and keeps them so. A pool can be owned by one
  // group only (checked). Calling again with the same types returns the same group.
  template <class... Ts>
  Group<Ts...> group() {
    static_assert(sizeof...(Ts) >= 2, "a group needs at least two components");
    std::vector<SparseSet*> sets{&pool<std::remove_const_t<Ts>>()...};
    GroupState& state = group_state(std::move(sets));
    return Group<Ts...>(&state, std::make_tuple(&pool<std::remove_const_t<Ts>>()...), tick_);
  }

  // --- frames -------------------------------------------------------------------------------
  // Ends the current change-detection frame: changed<T> starts empty again. Called by the game
  // loop once per frame, after extraction consumed this frame's changes. When the 32-bit
  // tick would wrap (~2 years at 60 Hz) all change history is dropped and ticks restart at
  // 1; a changed_since tick read before that sees no changes until it is refreshed.
  void advance_frame();
  // Current frame tick (starts at 1): value for changed_since.
  std::uint32_t tick() const noexcept { return tick_; }

  // Pools in registration order (canonical order for hashing/serialising state).
  std::span<const std::unique_ptr<SparseSet>> pools() const noexcept { return pools_; }

 private:
  template <class... Ts>
  std::tuple<Pool<std::remove_const_t<Ts>>*...> pools_of() {
    return std::make_tuple(
        static_cast<Pool<std::remove_const_t<Ts>>*>(find_set(component_key<Ts>()))...);
  }
  template <class T>
  ChangeFilter resolve(Changed<T> f) const noexcept {
    const SparseSet* p = find_set(component_key<T>());
    if (f.after == Changed<T>::kThisFrame) return ChangeFilter{p, 0, true};
    return ChangeFilter{p, f.after + 1, false};
  }

  SparseSet* find_set(ComponentKey key) const noexcept {
    const auto it = by_key_.find(key);
    return it == by_key_.end() ? nullptr : it->second;
  }
  SparseSet& add_pool(std::unique_ptr<SparseSet> pool);
  GroupState& group_state(std::vector<SparseSet*> sets);
  [[noreturn]] void fail_access(const char* what, std::string_view type, Entity e) const;
  // "op<Type>: entity(3v1) problem", for check messages.
  static std::string describe(const char* op, std::string_view type, Entity e, const char* problem);

  EntityAllocator entities_;
  std::vector<std::unique_ptr<SparseSet>> pools_;
  std::unordered_map<ComponentKey, SparseSet*> by_key_;
  std::vector<std::unique_ptr<GroupState>> groups_;
  std::uint32_t tick_ = 1;
};

}  // namespace halogen::ecs
