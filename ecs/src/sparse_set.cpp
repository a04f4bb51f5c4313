// Paged sparse set; see sparse_set.h.
#include "halogen/ecs/sparse_set.h"

#include <algorithm>
#include <utility>

#include "halogen/ecs/check.h"

namespace halogen::ecs {

SparseSet::~SparseSet() = default;

std::uint32_t& SparseSet::sparse_ref(std::uint32_t entity_index) {
  const std::uint32_t page = entity_index >> kPageBits;
  if (page >= pages_.size()) pages_.resize(page + 1);
  if (!pages_[page]) {
    pages_[page] = std::make_unique<std::uint32_t[]>(kPageSize);
    std::fill_n(pages_[page].get(), kPageSize, kNull);
  }
  return pages_[page][entity_index & (kPageSize - 1)];
}

std::uint32_t SparseSet::push_entity(Entity e, std::uint32_t tick) {
  HALOGEN_ECS_CHECK(dense_.size() < kNull, "SparseSet: pool full");
  const auto position = static_cast<std::uint32_t>(dense_.size());
  std::uint32_t& sparse = sparse_ref(e.index);
  dense_.push_back(e);
  ticks_.push_back(tick);
  sparse = position;
  last_write_ = tick;
  return position;
}

void SparseSet::reserve_entities(std::size_t n) {
  dense_.reserve(n);
  ticks_.reserve(n);
}

bool SparseSet::remove(Entity e) {
  const std::uint32_t i = index_of(e);
  if (i == kNull) return false;
  const auto last = static_cast<std::uint32_t>(dense_.size() - 1);
  move_last_payload_to(i);
  if (i != last) {
    const Entity moved = dense_[last];
    dense_[i] = moved;
    ticks_[i] = ticks_[last];
    pages_[moved.index >> kPageBits][moved.index & (kPageSize - 1)] = i;
  }
  dense_.pop_back();
  ticks_.pop_back();
  pages_[e.index >> kPageBits][e.index & (kPageSize - 1)] = kNull;
  return true;
}

void SparseSet::swap_positions(std::uint32_t i, std::uint32_t j) {
  if (i == j) return;
  swap_payload(i, j);
  std::swap(dense_[i], dense_[j]);
  std::swap(ticks_[i], ticks_[j]);
  pages_[dense_[i].index >> kPageBits][dense_[i].index & (kPageSize - 1)] = i;
  pages_[dense_[j].index >> kPageBits][dense_[j].index & (kPageSize - 1)] = j;
}

void SparseSet::reset_ticks() noexcept {
  std::fill(ticks_.begin(), ticks_.end(), 0u);
  last_write_ = 0;
}

}  // namespace halogen::ecs
