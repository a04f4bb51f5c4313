// GroupState: bookkeeping of an owning group (EnTT's "full-owning group"). The entities that
// have every owned component sit at positions [0, size) of each owned pool, in the same order,
// so a Group iterates them as plain parallel arrays. Registry calls the hooks around every
// structural change of an owned pool; nothing else should.
#pragma once

#include <cstddef>
#include <vector>

#include "halogen/ecs/component_key.h"
#include "halogen/ecs/sparse_set.h"

namespace halogen::ecs {

class GroupState {
 public:
  // Takes ownership of the pools' ordering and pulls in every entity already matching.
  explicit GroupState(std::vector<SparseSet*> pools);
  ~GroupState();
  GroupState(const GroupState&) = delete;
  GroupState& operator=(const GroupState&) = delete;

  // After `e` gained an owned component.
  void on_emplace(Entity e);
  // Before `e` loses an owned component (or is destroyed).
  void on_remove(Entity e);

  std::size_t size() const noexcept { return size_; }
  const std::vector<SparseSet*>& pools() const noexcept { return pools_; }
  bool owns_exactly(const std::vector<ComponentKey>& keys) const;

 private:
  std::vector<SparseSet*> pools_;
  std::size_t size_ = 0;
};

}  // namespace halogen::ecs
