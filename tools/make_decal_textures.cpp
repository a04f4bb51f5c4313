// halogen_make_decal_textures FOLDER: writes the procedural decal textures (decal_textures.h)
// as PNGs into FOLDER. assets/decals/ holds its output, committed; rerun it there after changing
// decal_textures.cpp (tests/render/decal_set_test.cpp fails until the PNGs match again):
//   build/tools/halogen_make_decal_textures assets/decals
#include <cstdio>
#include <filesystem>
#include <string>

#include "decal_textures.h"
#include "halogen/render/error.h"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: %s FOLDER\nwrites the decal textures of assets/decals/ as PNGs into FOLDER\n",
                 argc > 0 ? argv[0] : "halogen_make_decal_textures");
    return argc == 2 ? 0 : 2;
  }
  try {
    for (const halogen::tools::DecalTexture& t : halogen::tools::make_decal_textures()) {
      const std::string path = (std::filesystem::path(argv[1]) / t.file).string();
      halogen::render::write_image(t.image, path);
      std::printf("wrote %s (%ux%u)\n", path.c_str(), t.image.width, t.image.height);
    }
  } catch (const halogen::render::Error& e) {
    std::fprintf(stderr, "halogen_make_decal_textures: %s\n", e.what());
    return 1;
  }
  return 0;
}
