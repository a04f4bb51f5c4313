// Bump allocator; see byte_arena.h.
#include "halogen/ecs/byte_arena.h"

#include <algorithm>
#include <cstdint>

namespace halogen::ecs {

void* ByteArena::allocate(std::size_t size, std::size_t align) {
  if (!blocks_.empty()) {
    Block& b = blocks_.back();
    const auto base = reinterpret_cast<std::uintptr_t>(b.bytes.get());
    const std::uintptr_t p = (base + used_ + align - 1) & ~(std::uintptr_t{align} - 1);
    if (p + size <= base + b.size) {
      used_ = p + size - base;
      return reinterpret_cast<void*>(p);
    }
  }
  // new[] of std::byte is aligned for any fundamental type; over-allocate for stricter ones.
  const std::size_t block_size = std::max(kBlockSize, size + align);
  blocks_.push_back(Block{std::make_unique<std::byte[]>(block_size), block_size});
  used_ = 0;
  return allocate(size, align);
}

void ByteArena::adopt(ByteArena&& other) {
  for (Block& b : other.blocks_) adopted_.push_back(std::move(b));
  for (Block& b : other.adopted_) adopted_.push_back(std::move(b));
  other.blocks_.clear();
  other.adopted_.clear();
  other.used_ = 0;
}

void ByteArena::reset() noexcept {
  adopted_.clear();
  if (blocks_.size() > 1) {
    Block keep = std::move(blocks_.front());
    blocks_.clear();
    blocks_.push_back(std::move(keep));
  }
  used_ = 0;
}

}  // namespace halogen::ecs
