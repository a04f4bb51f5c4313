// halogen_gltf_check: loads each glTF named on the command line with load_gltf() (strict, or
// lenient with --lenient) and prints one line per file, "ok FILE" or "refused FILE: MESSAGE".
// The differential test against the Khronos validator (tests/render/gltf_oracle.py) runs it;
// by hand it answers "would Halogen load this file, and if not, why". Exit status 0 unless a
// load failed in a way other than a render::Error (that would be a bug).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "halogen/render/scene_asset.h"
#include "halogen/render/error.h"

int main(int argc, char** argv) {
  halogen::render::GltfOptions options;
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--lenient") == 0) {
      options.lenient = true;
      continue;
    }
    try {
      const halogen::render::SceneAsset a = halogen::render::load_gltf(argv[i], options);
      std::printf("ok %s (%zu warnings)\n", argv[i], a.warnings.size());
    } catch (const halogen::render::Error& e) {
      std::string m = e.what();
      for (char& c : m)
        if (c == '\n') c = ' ';
      std::printf("refused %s: %s\n", argv[i], m.c_str());
    } catch (const std::exception& e) {
      std::printf("crashed %s: %s\n", argv[i], e.what());
      status = 1;
    }
    std::fflush(stdout);
  }
  return status;
}
