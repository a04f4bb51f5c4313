// libFuzzer harness of the scene and level files: the input is written as levels/fuzz.json in a
// scratch tree whose gltf/ and decals/ link to the project's assets (so "../gltf/Fox/Fox.glb"
// resolves), then loaded as a level (render::load_scene_file + sandbox::make_level). It may
// refuse with render::Error; nothing else may happen (an ecs::Error would be the engine
// dying on bad input). Models come from one render::ModelCache for the whole run: decoding the
// same Fox for every input was half the harness's time, and the glTF loader has its own fuzzer.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.h"
#include "halogen/render/log.h"
#include "halogen/render/error.h"
#include "halogen/sandbox/level.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = halogen::fuzz::scratch() / "levels" / "fuzz.json";
  halogen::fuzz::write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    static halogen::render::ModelCache models;
    halogen::sandbox::load_level(file.string(), 16.0f / 9.0f, {}, &models);
  } catch (const halogen::render::Error&) {
  }
  return 0;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("HALOGEN_LOG", "error", 1);
  const std::filesystem::path root = halogen::fuzz::scratch();
  std::filesystem::create_directories(root / "levels");
  for (const char* d : {"gltf", "decals"}) {
    std::error_code ec;
    std::filesystem::create_directory_symlink(std::filesystem::path(HALOGEN_ASSET_DIR) / d, root / d, ec);
  }
  return 0;
}
