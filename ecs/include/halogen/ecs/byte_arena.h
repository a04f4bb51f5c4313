// ByteArena: bump allocator for CommandBuffer payloads. Blocks are never moved or freed until
// clear()/destruction, so recorded components stay where they were constructed (components
// need not be trivially relocatable) and recording costs no allocation per command.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace halogen::ecs {

class ByteArena {
 public:
  static constexpr std::size_t kBlockSize = 16 * 1024;

  ByteArena() = default;
  ByteArena(ByteArena&&) noexcept = default;
  ByteArena& operator=(ByteArena&&) noexcept = default;
  ByteArena(const ByteArena&) = delete;
  ByteArena& operator=(const ByteArena&) = delete;

  // Uninitialised storage; valid until reset().
  void* allocate(std::size_t size, std::size_t align);
  // Keeps the first block for reuse: a buffer recorded every frame stops allocating.
  void reset() noexcept;
  // Takes over `other`'s blocks (objects in them stay put) until the next reset().
  void adopt(ByteArena&& other);

 private:
  struct Block {
    std::unique_ptr<std::byte[]> bytes;
    std::size_t size = 0;
  };
  std::vector<Block> blocks_;
  std::vector<Block> adopted_;
  std::size_t used_ = 0;  // in blocks_.back()
};

}  // namespace halogen::ecs
