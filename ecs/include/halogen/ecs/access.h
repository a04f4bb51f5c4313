// Access: what a system declares it touches. The Scheduler orders two systems iff their
// accesses conflict (one writes what the other reads or writes, or either is exclusive);
// SystemContext refuses component access that was not declared.
#pragma once

#include <string_view>
#include <vector>

#include "halogen/ecs/component_key.h"

namespace halogen::ecs {

class Registry;

struct ComponentAccess {
  ComponentKey key;
  std::string_view name;
  // Creates the pool before a frame runs, so parallel systems never register types.
  void (*ensure_pool)(Registry&);
};

class Access {
 public:
  template <class T>
  Access& read() {
    if (!reads(component_key<T>())) reads_.push_back(make<T>());
    return *this;
  }
  // Write implies read.
  template <class T>
  Access& write() {
    if (!writes(component_key<T>())) writes_.push_back(make<T>());
    return *this;
  }
  // Direct structural changes through SystemContext::registry(): conflicts with every system.
  Access& exclusive() {
    exclusive_ = true;
    return *this;
  }

  bool reads(ComponentKey key) const noexcept;   // read or write declared
  bool writes(ComponentKey key) const noexcept;
  bool is_exclusive() const noexcept { return exclusive_; }
  bool conflicts_with(const Access& other) const noexcept;

  const std::vector<ComponentAccess>& read_list() const noexcept { return reads_; }
  const std::vector<ComponentAccess>& write_list() const noexcept { return writes_; }

 private:
  template <class T>
  static ComponentAccess make();

  std::vector<ComponentAccess> reads_;   // declared read-only
  std::vector<ComponentAccess> writes_;
  bool exclusive_ = false;
};

}  // namespace halogen::ecs

#include "halogen/ecs/registry.h"

namespace halogen::ecs {

template <class T>
ComponentAccess Access::make() {
  static_assert(std::is_same_v<T, std::remove_cv_t<T>>, "declare plain component types");
  return ComponentAccess{component_key<T>(), component_name<T>(), [](Registry& r) { r.pool<T>(); }};
}

}  // namespace halogen::ecs
