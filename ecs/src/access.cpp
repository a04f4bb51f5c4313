// Access declarations and their conflict rule; see access.h.
#include "halogen/ecs/access.h"

#include <algorithm>

namespace halogen::ecs {

namespace {
bool has_key(const std::vector<ComponentAccess>& list, ComponentKey key) {
  return std::any_of(list.begin(), list.end(), [&](const ComponentAccess& a) { return a.key == key; });
}
}  // namespace

bool Access::reads(ComponentKey key) const noexcept { return has_key(reads_, key) || has_key(writes_, key); }

bool Access::writes(ComponentKey key) const noexcept { return has_key(writes_, key); }

bool Access::conflicts_with(const Access& other) const noexcept {
  if (exclusive_ || other.exclusive_) return true;
  for (const ComponentAccess& w : writes_) {
    if (other.reads(w.key)) return true;
  }
  for (const ComponentAccess& w : other.writes_) {
    if (reads(w.key)) return true;
  }
  return false;
}

}  // namespace halogen::ecs
