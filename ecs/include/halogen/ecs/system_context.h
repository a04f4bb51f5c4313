// SystemContext: what a system body sees during Scheduler::run_frame. Gives views and
// component access limited to what the system declared (undeclared access fails
// HALOGEN_ECS_CHECK rather than racing silently), and the system's own CommandBuffer for
// structural changes, applied at the next sync point.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>

#include "halogen/ecs/access.h"
#include "halogen/ecs/changed.h"
#include "halogen/ecs/check.h"
#include "halogen/ecs/command_buffer.h"
#include "halogen/ecs/registry.h"

namespace halogen::ecs {

class SystemContext {
 public:
  SystemContext(Registry& registry, const Access& access, CommandBuffer& commands,
                std::string_view system)
      : registry_(registry), access_(access), commands_(commands), system_(system) {}

  // `const T` needs read (or write) access, plain T needs write access.
  template <class... Ts, class... Filters>
  View<Ts...> view(Filters... filters) const {
    (require<Ts>(), ...);
    (require_filter(filters), ...);
    return registry_.existing_view<Ts...>(filters...);
  }

  template <class T>
  const T& get(Entity e) const {
    require<const T>();
    return registry_.get<T>(e);
  }
  template <class T>
  const T* try_get(Entity e) const {
    require<const T>();
    return registry_.try_get<T>(e);
  }
  // T's pool, for many look-ups in a loop (null: nothing has T); needs read access.
  template <class T>
  const Pool<T>* find_pool() const {
    require<const T>();
    return registry_.find_pool<T>();
  }
  template <class T>
  T& write(Entity e) const {
    require<T>();
    return registry_.write<T>(e);
  }
  template <class T>
  T* try_write(Entity e) const {
    require<T>();
    return registry_.try_write<T>(e);
  }
  template <class T>
  bool has(Entity e) const {
    require<const T>();
    return registry_.has<T>(e);
  }

  // Whether e's T was written in the current frame (Registry::changed).
  template <class T>
  bool changed(Entity e) const {
    require<const T>();
    return registry_.changed<T>(e);
  }

  bool valid(Entity e) const noexcept { return registry_.valid(e); }
  std::uint32_t tick() const noexcept { return registry_.tick(); }
  std::string_view system_name() const noexcept { return system_; }

  CommandBuffer& commands() const noexcept { return commands_; }

  // Unrestricted registry, for systems declared Access::exclusive() only (checked).
  Registry& registry() const {
    HALOGEN_ECS_CHECK(access_.is_exclusive(),
                      "system " + std::string(system_) + " asked for the registry without Access::exclusive()");
    return registry_;
  }

 private:
  template <class T>
  void require() const {
    using U = std::remove_const_t<T>;
    if (access_.is_exclusive()) return;
    if constexpr (std::is_const_v<T>) {
      HALOGEN_ECS_CHECK(access_.reads(component_key<U>()),
                        "system " + std::string(system_) + " reads " + std::string(component_name<U>()) +
                            " without declaring it");
    } else {
      HALOGEN_ECS_CHECK(access_.writes(component_key<U>()),
                        "system " + std::string(system_) + " writes " + std::string(component_name<U>()) +
                            " without declaring it");
    }
  }
  template <class T>
  void require_filter(Changed<T>) const {
    require<const T>();
  }

  Registry& registry_;
  const Access& access_;
  CommandBuffer& commands_;
  std::string_view system_;
};

}  // namespace halogen::ecs
