// Deferred structural changes; see command_buffer.h.
#include "halogen/ecs/command_buffer.h"

#include "halogen/ecs/check.h"

namespace halogen::ecs {

CommandBuffer::~CommandBuffer() { clear(); }

CommandBuffer::CommandBuffer(CommandBuffer&& other) noexcept
    : commands_(std::move(other.commands_)),
      arena_(std::move(other.arena_)),
      placeholders_(std::exchange(other.placeholders_, 0)) {
  other.commands_.clear();
}

CommandBuffer& CommandBuffer::operator=(CommandBuffer&& other) noexcept {
  if (this != &other) {
    clear();
    commands_ = std::move(other.commands_);
    arena_ = std::move(other.arena_);
    placeholders_ = std::exchange(other.placeholders_, 0);
    other.commands_.clear();
  }
  return *this;
}

Entity CommandBuffer::create() {
  const Entity placeholder{placeholders_++, 0};
  commands_.push_back(Command{Op::kCreate, placeholder, nullptr, nullptr, nullptr});
  return placeholder;
}

void CommandBuffer::destroy(Entity e) {
  commands_.push_back(Command{Op::kDestroy, e, nullptr, nullptr, nullptr});
}

void CommandBuffer::splice(CommandBuffer&& other) {
  if (this == &other) return;
  const std::uint32_t offset = placeholders_;
  commands_.reserve(commands_.size() + other.commands_.size());
  for (Command c : other.commands_) {
    if (is_placeholder(c.entity)) c.entity.index += offset;
    commands_.push_back(c);
  }
  placeholders_ += other.placeholders_;
  arena_.adopt(std::move(other.arena_));
  // Payload ownership moved with the commands: other must not destroy them.
  other.commands_.clear();
  other.placeholders_ = 0;
}

ApplyResult CommandBuffer::apply(Registry& registry) {
  ApplyResult result;
  result.created.reserve(placeholders_);
  for (const Command& c : commands_) {
    if (c.op == Op::kCreate) {
      result.created.push_back(registry.create());
      ++result.applied;
      continue;
    }
    Entity target = c.entity;
    if (is_placeholder(target)) {
      HALOGEN_ECS_CHECK(target.index < result.created.size(),
                        "CommandBuffer: placeholder " + std::to_string(target.index) +
                            " was not created by this buffer (or used before its create)");
      target = result.created[target.index];
    }
    if (!registry.valid(target)) {
      ++result.skipped;
      continue;
    }
    switch (c.op) {
      case Op::kDestroy: registry.destroy(target); break;
      case Op::kEmplace:
      case Op::kRemove: c.apply(registry, target, c.payload); break;
      case Op::kCreate: break;
    }
    ++result.applied;
  }
  clear();
  return result;
}

void CommandBuffer::clear() noexcept {
  for (const Command& c : commands_) {
    if (c.destroy_payload != nullptr) c.destroy_payload(c.payload);
  }
  commands_.clear();
  arena_.reset();
  placeholders_ = 0;
}

}  // namespace halogen::ecs
