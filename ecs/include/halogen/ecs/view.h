// View<Ts...>: iterates the entities that have every component in Ts, driven from the smallest
// pool, calling fn(Ts&...) or fn(Entity, Ts&...). Made by Registry::view and
// SystemContext::view; cheap to construct, holds no state beyond pool pointers.
//
// A non-const T is write access: every visited component is marked changed this frame, which
// is what makes changed<T> trustworthy. Ask for `const T` when only reading.
// Iteration order is the packed order of the driving pool, so it depends only on the sequence
// of operations, never on addresses or timing.
// Adding/removing components of the viewed types while iterating is not allowed; record a
// CommandBuffer instead.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "halogen/ecs/check.h"
#include "halogen/ecs/pool.h"

namespace halogen::ecs {

// A changed<T> filter resolved against a registry: pool plus the minimum tick that passes.
struct ChangeFilter {
  const SparseSet* pool = nullptr;
  std::uint32_t min_tick = 0;  // ignored when this_frame
  bool this_frame = true;      // threshold is the registry tick at iteration time
};

template <class... Ts>
class View {
  static_assert(sizeof...(Ts) >= 1, "a view needs at least one component");
  static constexpr std::size_t N = sizeof...(Ts);

  template <class T>
  using PoolOf = Pool<std::remove_const_t<T>>;
  template <std::size_t K>
  using TypeAt = std::tuple_element_t<K, std::tuple<Ts...>>;

 public:
  static constexpr std::size_t kMaxFilters = 4;

  // `tick` is the registry's frame counter, read at each access so a view kept across frames
  // marks writes with the current frame.
  View(std::tuple<PoolOf<Ts>*...> pools, std::span<const ChangeFilter> filters,
       const std::uint32_t& tick)
      : pools_(pools), tick_(&tick) {
    for (const ChangeFilter& f : filters) {
      // No pool for a filtered type: nothing can have changed, the view is empty.
      if (f.pool == nullptr) filtered_out_ = true;
      if (f.pool == nullptr) continue;
      HALOGEN_ECS_CHECK(filter_count_ < kMaxFilters, "View: too many changed<> filters");
      // A filter on a viewed type reads the tick at the position the view resolved anyway.
      std::uint8_t k = 0;
      std::uint8_t match = N;
      std::apply([&](auto*... p) {
        ((static_cast<const SparseSet*>(p) == f.pool ? (match = k) : 0, ++k), ...);
      }, pools_);
      filter_component_[filter_count_] = match;
      filters_[filter_count_++] = f;
    }
  }

  // Upper bound on the number of entities visited: size of the driving pool.
  std::size_t size_hint() const noexcept {
    if (missing_pool()) return 0;
    std::size_t best = ~std::size_t{0};
    std::apply([&](auto*... p) { ((best = std::min(best, p->size())), ...); }, pools_);
    for (std::uint8_t f = 0; f < filter_count_; ++f) best = std::min(best, filters_[f].pool->size());
    return best;
  }

  bool contains(Entity e) const noexcept {
    if (missing_pool()) return false;
    bool all = std::apply([&](auto*... p) { return (p->contains(e) && ...); }, pools_);
    return all && passes_filters(e);
  }

  // Component of an entity in the view; precondition (checked) contains(e). Marks changed
  // when T is a write component of this view.
  template <class T>
  decltype(auto) get(Entity e) const {
    constexpr std::size_t K = index_of_type<T>();
    auto* pool = std::get<K>(pools_);
    HALOGEN_ECS_CHECK(pool != nullptr && pool->contains(e),
                      "View::get<" + std::string(component_name<T>()) + ">: " + to_string(e) +
                          " is dead or lacks the component");
    const std::uint32_t i = pool->index_of(e);
    if constexpr (std::is_const_v<TypeAt<K>>) {
      return static_cast<const std::remove_const_t<T>&>(pool->data()[i]);
    } else {
      pool->mark_changed(i, *tick_);
      return static_cast<std::remove_const_t<T>&>(pool->data()[i]);
    }
  }

  template <class F>
  void each(F&& fn) const {
    if (missing_pool()) return;
    // Drive from the smallest pool: a view costs O(smallest), not O(largest).
    std::size_t lead = 0;
    std::size_t best = std::get<0>(pools_)->size();
    std::apply([&](auto*... p) {
      std::size_t k = 0;
      ((p->size() < best ? (best = p->size(), lead = k) : 0, ++k), ...);
    }, pools_);
    const SparseSet* filter_lead = nullptr;
    for (std::uint8_t f = 0; f < filter_count_; ++f) {
      if (filters_[f].pool->size() < best) {
        best = filters_[f].pool->size();
        filter_lead = filters_[f].pool;
      }
    }
    if (filter_lead != nullptr) {
      each_led_by(*filter_lead, fn);
      return;
    }
    dispatch_lead(lead, fn, std::make_index_sequence<N>{});
  }

 private:
  template <class T, std::size_t K = 0>
  static constexpr std::size_t index_of_type() {
    static_assert(K < N, "View::get: type is not part of this view");
    if constexpr (std::is_same_v<std::remove_const_t<TypeAt<K>>, std::remove_const_t<T>>) {
      return K;
    } else {
      return index_of_type<T, K + 1>();
    }
  }

  bool missing_pool() const noexcept {
    if (filtered_out_) return true;
    return std::apply([](auto*... p) { return ((p == nullptr) || ...); }, pools_);
  }

  bool passes_filters(Entity e) const noexcept {
    for (std::uint8_t f = 0; f < filter_count_; ++f) {
      const SparseSet& p = *filters_[f].pool;
      const std::uint32_t i = p.slot(e.index);
      const std::uint32_t min_tick = filters_[f].this_frame ? *tick_ : filters_[f].min_tick;
      if (i == SparseSet::kNull || p.changed_ticks()[i] < min_tick) return false;
    }
    return true;
  }

  template <class F, std::size_t... K>
  void dispatch_lead(std::size_t lead, F& fn, std::index_sequence<K...>) const {
    if (filter_count_ != 0) {
      ((lead == K ? (each_led_filtered<K>(fn), 0) : 0), ...);
    } else {
      ((lead == K ? (each_led<K>(fn), 0) : 0), ...);
    }
  }

  // Per-pool raw pointers for the duration of one each(): keeps the inner loop free of
  // vector bookkeeping.
  struct Cursor {
    std::tuple<std::remove_const_t<Ts>*...> data;
    std::array<std::uint32_t*, N> ticks;
    std::array<const std::unique_ptr<std::uint32_t[]>*, N> pages;
    std::array<std::size_t, N> page_counts;
    std::uint32_t tick;
  };

  Cursor cursor() const {
    Cursor c;
    c.tick = *tick_;
    c.data = std::apply([](auto*... p) { return std::make_tuple(p->data().data()...); }, pools_);
    std::size_t k = 0;
    std::apply([&](auto*... p) {
      ((c.ticks[k] = p->changed_ticks_data(), c.pages[k] = p->pages_data(),
        c.page_counts[k] = p->page_count(), ++k), ...);
    }, pools_);
    return c;
  }

  template <std::size_t K>
  decltype(auto) ref(const Cursor& c, std::uint32_t i) const {
    if constexpr (std::is_const_v<TypeAt<K>>) {
      return static_cast<const std::remove_const_t<TypeAt<K>>&>(std::get<K>(c.data)[i]);
    } else {
      c.ticks[K][i] = c.tick;
      return static_cast<std::remove_const_t<TypeAt<K>>&>(std::get<K>(c.data)[i]);
    }
  }

  template <class F, std::size_t... K>
  void call(F& fn, const Cursor& c, Entity e, const std::array<std::uint32_t, N>& at,
            std::index_sequence<K...>) const {
    if constexpr (std::is_invocable_v<F&, Entity, decltype(ref<K>(c, 0))...>) {
      fn(e, ref<K>(c, at[K])...);
    } else {
      static_assert(std::is_invocable_v<F&, decltype(ref<K>(c, 0))...>,
                    "View::each: callback must take (Ts&...) or (Entity, Ts&...)");
      fn(ref<K>(c, at[K])...);
    }
  }

  // Pool-level "written this frame" flag for every write component (see last_write_tick).
  void note_writes() const { note_writes_impl(std::make_index_sequence<N>{}); }
  template <std::size_t... K>
  void note_writes_impl(std::index_sequence<K...>) const {
    ((std::is_const_v<TypeAt<K>> ? void() : std::get<K>(pools_)->note_write(*tick_)), ...);
  }

  bool passes_filters(const Cursor& c, Entity e, const std::array<std::uint32_t, N>& at) const noexcept {
    for (std::uint8_t f = 0; f < filter_count_; ++f) {
      const std::uint32_t min_tick = filters_[f].this_frame ? c.tick : filters_[f].min_tick;
      const std::uint8_t k = filter_component_[f];
      if (k != N) {
        if (c.ticks[k][at[k]] < min_tick) return false;
        continue;
      }
      const SparseSet& p = *filters_[f].pool;
      const std::uint32_t i = p.slot(e.index);
      if (i == SparseSet::kNull || p.changed_ticks()[i] < min_tick) return false;
    }
    return true;
  }

  template <std::size_t L, class F>
  void each_led(F& fn) const {
    const auto& lead = *std::get<L>(pools_);
    const Cursor c = cursor();
    const Entity* entities = lead.entities().data();
    const auto n = static_cast<std::uint32_t>(lead.size());
    if (n != 0) note_writes();
    std::array<std::uint32_t, N> at{};
    // Pools filled in the same order (the usual case: entities spawned with all their
    // components) hold the same entities at the same positions. Where a whole block matches,
    // skip the sparse lookups and walk the arrays in lockstep like a group does.
    constexpr std::uint32_t kBlock = 128;
    for (std::uint32_t base = 0; base < n; base += kBlock) {
      const std::uint32_t end = std::min(n, base + kBlock);
      if constexpr (N > 1) {
        if (aligned<L>(entities, base, end, std::make_index_sequence<N>{})) {
          for (std::uint32_t i = base; i < end; ++i) {
            call_aligned(fn, c, entities[i], i, std::make_index_sequence<N>{});
          }
          continue;
        }
      }
      for (std::uint32_t i = base; i < end; ++i) {
        const Entity e = entities[i];
        if (!resolve_all<L>(c, e, i, at, std::make_index_sequence<N>{})) continue;
        call(fn, c, e, at, std::make_index_sequence<N>{});
      }
    }
  }

  // With changed<> filters. A filter on the driving type is checked first, on the tick array
  // alone: extraction then costs one 4-byte load per unchanged entity.
  template <std::size_t L, class F>
  void each_led_filtered(F& fn) const {
    const auto& lead = *std::get<L>(pools_);
    const Cursor c = cursor();
    const Entity* entities = lead.entities().data();
    const std::uint32_t* lead_ticks = c.ticks[L];
    const auto n = static_cast<std::uint32_t>(lead.size());
    std::uint32_t lead_min = 0;
    for (std::uint8_t f = 0; f < filter_count_; ++f) {
      if (filter_component_[f] == L) {
        lead_min = std::max(lead_min, filters_[f].this_frame ? c.tick : filters_[f].min_tick);
      }
    }
    if (n != 0) note_writes();
    std::array<std::uint32_t, N> at{};
    for (std::uint32_t i = 0; i < n; ++i) {
      if (lead_ticks[i] < lead_min) continue;
      const Entity e = entities[i];
      if (!resolve_all<L>(c, e, i, at, std::make_index_sequence<N>{})) continue;
      if (!passes_filters(c, e, at)) continue;
      call(fn, c, e, at, std::make_index_sequence<N>{});
    }
  }

  // Whether every pool holds exactly lead's entities at positions [base, end).
  template <std::size_t L, std::size_t... K>
  bool aligned(const Entity* lead, std::uint32_t base, std::uint32_t end,
               std::index_sequence<K...>) const {
    auto same = [&](const SparseSet& p) {
      return p.size() >= end &&
             std::memcmp(p.entities().data() + base, lead + base, (end - base) * sizeof(Entity)) == 0;
    };
    return ((K == L || same(*std::get<K>(pools_))) && ...);
  }

  template <class F, std::size_t... K>
  void call_aligned(F& fn, const Cursor& c, Entity e, std::uint32_t i, std::index_sequence<K...>) const {
    if constexpr (std::is_invocable_v<F&, Entity, decltype(ref<K>(c, 0))...>) {
      fn(e, ref<K>(c, i)...);
    } else {
      fn(ref<K>(c, i)...);
    }
  }

  template <class F>
  void each_led_by(const SparseSet& lead, F& fn) const {
    const Cursor c = cursor();
    const Entity* entities = lead.entities().data();
    const auto n = static_cast<std::uint32_t>(lead.size());
    if (n != 0) note_writes();
    std::array<std::uint32_t, N> at{};
    for (std::uint32_t i = 0; i < n; ++i) {
      const Entity e = entities[i];
      if (!resolve_all<N>(c, e, i, at, std::make_index_sequence<N>{})) continue;
      if (!passes_filters(e)) continue;
      call(fn, c, e, at, std::make_index_sequence<N>{});
    }
  }

  // Position of `e` in every pool; the driving pool L already knows it (i).
  template <std::size_t L, std::size_t... K>
  static bool resolve_all(const Cursor& c, Entity e, std::uint32_t i,
                          std::array<std::uint32_t, N>& at, std::index_sequence<K...>) {
    return (resolve<L, K>(c, e, i, at[K]) && ...);
  }
  // Same as SparseSet::slot, on the hoisted page table.
  template <std::size_t L, std::size_t K>
  static bool resolve(const Cursor& c, Entity e, std::uint32_t i, std::uint32_t& out) {
    if constexpr (K == L) {
      out = i;
      return true;
    } else {
      const std::uint32_t page = e.index >> SparseSet::kPageBits;
      if (page >= c.page_counts[K]) return false;
      const std::uint32_t* slots = c.pages[K][page].get();
      if (slots == nullptr) return false;
      out = slots[e.index & (SparseSet::kPageSize - 1)];
      return out != SparseSet::kNull;
    }
  }

  std::tuple<PoolOf<Ts>*...> pools_;
  std::array<ChangeFilter, kMaxFilters> filters_{};
  std::array<std::uint8_t, kMaxFilters> filter_component_{};  // viewed type index, or N
  std::uint8_t filter_count_ = 0;
  bool filtered_out_ = false;
  const std::uint32_t* tick_;
};

}  // namespace halogen::ecs
