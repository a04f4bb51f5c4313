// Rng: the random source of one script (math.random, halogen.random). xoshiro256** seeded
// through splitmix64, so a script's sequence depends only on its seed (level seed, path,
// entity), never on the clock or on addresses, as Lua's own math.random would. Its statistics
// over a day of draws are measured in tests/stability/time_test.cpp.
#pragma once

#include <cstdint>
#include <string_view>

namespace halogen::scripts {

inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

class Rng {
 public:
  void seed(std::uint64_t seed) {
    for (std::uint64_t& w : s_) w = splitmix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n] (rejection sampling: no modulo bias).
  std::uint64_t below_or_equal(std::uint64_t n) {
    if (n == ~0ull) return next();
    const std::uint64_t bound = n + 1;
    const std::uint64_t limit = ~0ull - (~0ull % bound);
    std::uint64_t r;
    do r = next();
    while (r >= limit);
    return r % bound;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4] = {1, 2, 3, 4};
};

}  // namespace halogen::scripts
