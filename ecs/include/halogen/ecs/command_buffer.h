// CommandBuffer: structural changes (create, destroy, emplace, remove) recorded where they
// cannot be applied directly — inside parallel systems — and applied later, at a sync point,
// on one thread. The Scheduler gives each system its own buffer and applies them in system
// registration order, so the resulting world does not depend on thread timing.
//
// Semantics at apply time, in recording order:
//   - create() returns a placeholder (generation 0) usable in later commands of the same
//     buffer; apply maps it to a real entity, created in recording order;
//   - emplace<T> on an entity that already has T replaces it (last recorded wins);
//   - commands on an entity that is not alive by then (destroyed by an earlier command or
//     buffer, a stale id, null) are skipped and counted in ApplyResult::skipped; the
//     generation check guarantees they never land on a recycled slot;
//   - a placeholder beyond this buffer's creates fails HALOGEN_ECS_CHECK. Placeholders are
//     local to their buffer: passing one to another buffer is a bug this cannot always see.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "halogen/ecs/byte_arena.h"
#include "halogen/ecs/entity.h"
#include "halogen/ecs/pool.h"  // make_component

namespace halogen::ecs {

class Registry;

struct ApplyResult {
  std::size_t applied = 0;
  std::size_t skipped = 0;       // targeted an entity dead at apply time
  std::vector<Entity> created;   // real entity of placeholder k at position k
};

class CommandBuffer {
 public:
  CommandBuffer() = default;
  ~CommandBuffer();
  CommandBuffer(CommandBuffer&& other) noexcept;
  CommandBuffer& operator=(CommandBuffer&& other) noexcept;
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;

  Entity create();
  void destroy(Entity e);

  template <class T, class... Args>
  void emplace(Entity e, Args&&... args) {
    static_assert(std::is_move_constructible_v<T>, "recorded components are moved at apply");
    void* storage = arena_.allocate(sizeof(T), alignof(T));
    T* payload = ::new (storage) T(make_component<T>(std::forward<Args>(args)...));
    commands_.push_back(Command{Op::kEmplace, e, payload, &emplace_thunk<T>, &destroy_thunk<T>});
  }

  template <class T>
  void remove(Entity e) {
    commands_.push_back(Command{Op::kRemove, e, nullptr, &remove_thunk<T>, nullptr});
  }

  // Appends `other`'s commands as if they had been recorded here, renumbering its
  // placeholders; `other` is left empty. For a system that fans out over threads: give each
  // chunk its own buffer and splice them in chunk order, which keeps the result independent
  // of which thread ran which chunk.
  void splice(CommandBuffer&& other);

  // Applies and clears. Single-threaded, like every structural change.
  ApplyResult apply(Registry& registry);
  void clear() noexcept;

  bool empty() const noexcept { return commands_.empty(); }
  std::size_t size() const noexcept { return commands_.size(); }

  static constexpr bool is_placeholder(Entity e) noexcept {
    return e.generation == 0 && e.index != ~0u;
  }

 private:
  enum class Op : std::uint8_t { kCreate, kDestroy, kEmplace, kRemove };
  using ApplyFn = void (*)(Registry&, Entity, void* payload);
  using DestroyFn = void (*)(void* payload) noexcept;

  struct Command {
    Op op;
    Entity entity;
    void* payload;
    ApplyFn apply;
    DestroyFn destroy_payload;
  };

  template <class T>
  static void emplace_thunk(Registry& r, Entity e, void* payload);
  template <class T>
  static void remove_thunk(Registry& r, Entity e, void* payload);
  template <class T>
  static void destroy_thunk(void* payload) noexcept {
    static_cast<T*>(payload)->~T();
  }

  std::vector<Command> commands_;
  ByteArena arena_;
  std::uint32_t placeholders_ = 0;
};

}  // namespace halogen::ecs

// The thunks need the full Registry; registry.h does not depend on this header.
#include "halogen/ecs/registry.h"

namespace halogen::ecs {

template <class T>
void CommandBuffer::emplace_thunk(Registry& r, Entity e, void* payload) {
  r.emplace_or_replace<T>(e, std::move(*static_cast<T*>(payload)));
}

template <class T>
void CommandBuffer::remove_thunk(Registry& r, Entity e, void*) {
  r.remove<T>(e);
}

}  // namespace halogen::ecs
