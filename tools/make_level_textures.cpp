// halogen_make_level_textures PARAMS.json: writes the level's tiling material textures
// (level_textures.h) as PNGs next to the parameter file. assets/textures/ holds the parameters
// and the output, both committed; rerun after changing either (tests/render/
// level_textures_test.cpp fails until the PNGs match again):
//   build/tools/halogen_make_level_textures assets/textures/level_textures.json
#include <cstdio>
#include <filesystem>
#include <string>

#include "halogen/render/error.h"
#include "level_textures.h"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: %s PARAMS.json\nwrites the level's tiling textures described there as PNGs next to it\n",
                 argc > 0 ? argv[0] : "halogen_make_level_textures");
    return argc == 2 ? 0 : 2;
  }
  try {
    const auto params = halogen::tools::read_level_texture_params(argv[1]);
    const std::filesystem::path folder = std::filesystem::path(argv[1]).parent_path();
    for (const halogen::tools::LevelTexture& t : halogen::tools::make_level_textures(params)) {
      const std::string path = (folder / t.file).string();
      halogen::render::write_image(t.image, path);
      std::printf("wrote %s (%ux%u)\n", path.c_str(), t.image.width, t.image.height);
    }
  } catch (const halogen::render::Error& e) {
    std::fprintf(stderr, "halogen_make_level_textures: %s\n", e.what());
    return 1;
  }
  return 0;
}
