// Group<Ts...>: fast path over the entities that have all of Ts (2..N components) when the
// registry keeps those pools aligned for it (an owning group, see group_state.h). Iteration
// is a plain loop over parallel packed arrays, no sparse lookups. Made by Registry::group.
// Like View, a non-const T is write access and marks visited components changed.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include "halogen/ecs/group_state.h"
#include "halogen/ecs/pool.h"

namespace halogen::ecs {

template <class... Ts>
class Group {
  static constexpr std::size_t N = sizeof...(Ts);
  template <class T>
  using PoolOf = Pool<std::remove_const_t<T>>;
  template <std::size_t K>
  using TypeAt = std::tuple_element_t<K, std::tuple<Ts...>>;

 public:
  // `tick` is the registry's frame counter, read at each() so a handle kept across frames
  // marks writes with the current frame.
  Group(const GroupState* state, std::tuple<PoolOf<Ts>*...> pools, const std::uint32_t& tick)
      : state_(state), pools_(pools), tick_(&tick) {}

  std::size_t size() const noexcept { return state_->size(); }

  // Entities of the group in iteration order.
  std::span<const Entity> entities() const noexcept {
    return std::get<0>(pools_)->entities().first(size());
  }

  template <class F>
  void each(F&& fn) const {
    each_impl(fn, std::make_index_sequence<N>{});
  }

 private:
  template <class F, std::size_t... K>
  void each_impl(F& fn, std::index_sequence<K...>) const {
    const auto n = static_cast<std::uint32_t>(size());
    if (n == 0) return;
    const auto data = std::make_tuple(std::get<K>(pools_)->data().data()...);
    const Entity* entities = std::get<0>(pools_)->entities().data();
    for (std::uint32_t i = 0; i < n; ++i) {
      if constexpr (std::is_invocable_v<F&, Entity, TypeAt<K>&...>) {
        fn(entities[i], static_cast<TypeAt<K>&>(std::get<K>(data)[i])...);
      } else {
        static_assert(std::is_invocable_v<F&, TypeAt<K>&...>,
                      "Group::each: callback must take (Ts&...) or (Entity, Ts&...)");
        fn(static_cast<TypeAt<K>&>(std::get<K>(data)[i])...);
      }
    }
    // The whole [0, n) range of every write pool was handed out: stamp it in one pass
    // instead of one scattered store per element.
    ((std::is_const_v<TypeAt<K>> ? void() : stamp(*std::get<K>(pools_), n)), ...);
  }

  void stamp(SparseSet& pool, std::uint32_t n) const {
    std::uint32_t* ticks = pool.changed_ticks_data();
    std::fill(ticks, ticks + n, *tick_);
    pool.note_write(*tick_);
  }

  const GroupState* state_;
  std::tuple<PoolOf<Ts>*...> pools_;
  const std::uint32_t* tick_;
};

}  // namespace halogen::ecs
