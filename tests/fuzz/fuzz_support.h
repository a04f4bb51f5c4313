// Shared by the libFuzzer harnesses of tests/fuzz: a private scratch folder per process (on
// /dev/shm when there is one) where a harness writes the files an input stands for, since the
// loaders read files by path, as the engine does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace halogen::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("halogen_fuzz." + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Splits `data` at every "\n--8<--\n": the main file first, then the external files.
template <class F>
void for_each_part(const std::uint8_t* data, std::size_t size, F&& f) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  static constexpr std::string_view kCut = "\n--8<--\n";
  std::size_t at = 0;
  for (int index = 0;; ++index) {
    const std::size_t next = all.find(kCut, at);
    f(index, all.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) return;
    at = next + kCut.size();
  }
}

}  // namespace halogen::fuzz
