// Owning-group maintenance; see group_state.h.
#include "halogen/ecs/group_state.h"

#include <algorithm>

namespace halogen::ecs {

GroupState::GroupState(std::vector<SparseSet*> pools) : pools_(std::move(pools)) {
  for (SparseSet* p : pools_) p->set_owner(this);
  // Copy: on_emplace reorders the very arrays being walked.
  const auto smallest = *std::min_element(pools_.begin(), pools_.end(),
      [](const SparseSet* a, const SparseSet* b) { return a->size() < b->size(); });
  const std::vector<Entity> candidates(smallest->entities().begin(), smallest->entities().end());
  for (Entity e : candidates) on_emplace(e);
}

GroupState::~GroupState() {
  for (SparseSet* p : pools_) p->set_owner(nullptr);
}

void GroupState::on_emplace(Entity e) {
  for (const SparseSet* p : pools_) {
    if (!p->contains(e)) return;
  }
  if (pools_.front()->index_of(e) < size_) return;  // already grouped (replace, not add)
  const auto target = static_cast<std::uint32_t>(size_);
  for (SparseSet* p : pools_) p->swap_positions(p->index_of(e), target);
  ++size_;
}

void GroupState::on_remove(Entity e) {
  const std::uint32_t i = pools_.front()->index_of(e);
  if (i == SparseSet::kNull || i >= size_) return;
  --size_;
  const auto last = static_cast<std::uint32_t>(size_);
  for (SparseSet* p : pools_) p->swap_positions(p->index_of(e), last);
}

bool GroupState::owns_exactly(const std::vector<ComponentKey>& keys) const {
  if (keys.size() != pools_.size()) return false;
  return std::all_of(keys.begin(), keys.end(), [&](ComponentKey k) {
    return std::any_of(pools_.begin(), pools_.end(),
                       [&](const SparseSet* p) { return p->key() == k; });
  });
}

}  // namespace halogen::ecs
