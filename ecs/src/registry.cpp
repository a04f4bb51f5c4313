// Registry: non-template parts; see registry.h.
#include "halogen/ecs/registry.h"

namespace halogen::ecs {

Registry::Registry(RegistryConfig config) : entities_(config.max_generation), tick_(config.first_tick) {
  HALOGEN_ECS_CHECK(tick_ >= 1 && tick_ < ~0u - 1, "RegistryConfig: first_tick must be in [1, 2^32-3]");
}

Registry::~Registry() {
  groups_.clear();  // groups point into pools; drop them first
}

void Registry::create(std::span<Entity> out) {
  for (Entity& e : out) e = entities_.create();
}

void Registry::destroy(Entity e) {
  HALOGEN_ECS_CHECK(valid(e), "destroy of dead or stale " + to_string(e));
  for (const auto& p : pools_) {
    if (!p->contains(e)) continue;
    if (p->owner() != nullptr) p->owner()->on_remove(e);
    p->remove(e);
  }
  entities_.release(e);
}

void Registry::advance_frame() {
  if (tick_ == ~0u - 1) {
    // Ticks would wrap and old writes would look new: forget all history once per ~2 years
    // of 60 Hz frames rather than compare ticks modulo 2^32 on every access.
    for (const auto& p : pools_) p->reset_ticks();
    tick_ = 1;
    return;
  }
  ++tick_;
}

SparseSet& Registry::add_pool(std::unique_ptr<SparseSet> pool) {
  SparseSet& ref = *pool;
  by_key_.emplace(ref.key(), &ref);
  pools_.push_back(std::move(pool));
  return ref;
}

GroupState& Registry::group_state(std::vector<SparseSet*> sets) {
  std::vector<ComponentKey> keys;
  for (const SparseSet* s : sets) keys.push_back(s->key());
  for (const auto& g : groups_) {
    if (g->owns_exactly(keys)) return *g;
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    HALOGEN_ECS_CHECK(sets[i]->owner() == nullptr,
                      "group: pool " + std::string(sets[i]->name()) + " is already owned by another group");
    for (std::size_t j = 0; j < i; ++j) {
      HALOGEN_ECS_CHECK(sets[i] != sets[j], "group: component listed twice");
    }
  }
  groups_.push_back(std::make_unique<GroupState>(std::move(sets)));
  return *groups_.back();
}

std::string Registry::describe(const char* op, std::string_view type, Entity e, const char* problem) {
  // Appended piecewise: g++ 12 -Wrestrict misfires on long operator+ chains.
  std::string out(op);
  out += '<';
  out += type;
  out += ">: ";
  out += to_string(e);
  out += ' ';
  out += problem;
  return out;
}

void Registry::fail_access(const char* what, std::string_view type, Entity e) const {
  detail::check_failed(__FILE__, __LINE__,
                       describe(what, type, e, valid(e) ? "lacks the component" : "is dead or stale"));
}

}  // namespace halogen::ecs
