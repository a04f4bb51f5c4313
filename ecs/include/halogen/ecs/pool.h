// Pool<T>: tightly packed storage of one component type, parallel to its SparseSet's entity
// array. Created and owned by Registry; views and groups read its arrays directly.
#pragma once

#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "halogen/ecs/sparse_set.h"

namespace halogen::ecs {

// A T from `args`: T(args...) where that names a constructor, T{args...} for an aggregate.
// C++20 allows parentheses for aggregates too, but clang 14 (the sanitizer and fuzzing build,
// tools/sanitize.sh) does not implement that yet.
template <class T, class... Args>
T make_component(Args&&... args) {
  if constexpr (std::is_constructible_v<T, Args&&...>)
    return T(std::forward<Args>(args)...);
  else
    return T{std::forward<Args>(args)...};
}

template <class T>
class Pool final : public SparseSet {
  static_assert(!std::is_const_v<T> && !std::is_reference_v<T>, "Pool<T> needs a plain type");
  static_assert(std::is_move_constructible_v<T> && std::is_move_assignable_v<T>,
                "components are relocated by swap-and-pop; they must be movable");

 public:
  Pool() : SparseSet(component_key<T>(), component_name<T>()) {}

  // Precondition: !contains(e) (Registry checks it).
  template <class... Args>
  T& emplace(Entity e, std::uint32_t tick, Args&&... args) {
    if constexpr (std::is_constructible_v<T, Args&&...>)
      data_.emplace_back(std::forward<Args>(args)...);
    else
      data_.push_back(make_component<T>(std::forward<Args>(args)...));
    try {
      push_entity(e, tick);
    } catch (...) {
      data_.pop_back();
      throw;
    }
    return data_.back();
  }

  void reserve(std::size_t n) {
    data_.reserve(n);
    reserve_entities(n);
  }

  // Payload in packed order, parallel to entities().
  std::span<T> data() noexcept { return data_; }
  std::span<const T> data() const noexcept { return data_; }

  T* try_get(Entity e) noexcept {
    const std::uint32_t i = index_of(e);
    return i == kNull ? nullptr : &data_[i];
  }
  const T* try_get(Entity e) const noexcept {
    const std::uint32_t i = index_of(e);
    return i == kNull ? nullptr : &data_[i];
  }

 private:
  void swap_payload(std::uint32_t i, std::uint32_t j) override {
    using std::swap;
    swap(data_[i], data_[j]);
  }
  void move_last_payload_to(std::uint32_t i) override {
    if (i + 1 != data_.size()) data_[i] = std::move(data_.back());
    data_.pop_back();
  }

  std::vector<T> data_;
};

}  // namespace halogen::ecs
