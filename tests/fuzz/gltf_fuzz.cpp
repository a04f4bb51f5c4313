// libFuzzer harness of load_gltf(): the input is a glTF or GLB file followed by the external
// files it may name (parts cut by "\n--8<--\n", written as a.bin, b.png, c.bin in the model's
// folder), loaded strictly and then leniently. Either may refuse with render::Error; nothing
// else may happen (a crash, a sanitizer report, another exception, a hang).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.h"
#include "halogen/render/log.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const names[] = {"model.gltf", "a.bin", "b.png", "c.bin"};
  const std::filesystem::path dir = halogen::fuzz::scratch() / "gltf";
  std::filesystem::create_directories(dir);
  for (const char* n : names) std::filesystem::remove(dir / n);
  halogen::fuzz::for_each_part(data, size, [&](int i, std::string_view part) {
    if (i < 4) halogen::fuzz::write_file(dir / names[i], part);
  });
  for (bool lenient : {false, true}) {
    try {
      halogen::render::load_gltf((dir / names[0]).string(), halogen::render::GltfOptions{lenient});
    } catch (const halogen::render::Error&) {
    }
  }
  return 0;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("HALOGEN_LOG", "error", 1);  // a warning per input would drown the output (read once)
  return 0;
}
