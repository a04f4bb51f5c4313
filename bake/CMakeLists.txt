# bake/: the CPU ray tracer (Embree 3) on the fiber job system: ground-truth frames for
# error_bench, and the baker of static light. Reads render's CPU-side data (SceneAsset,
# FrameDescription, HostImage, the shared encoding header: halogen::render_data) and never
# touches Vulkan. The library is halogen_bake_lib: halogen_bake is the bake command (tools/).
find_package(embree 3 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

add_library(halogen_bake_lib
  src/baked_level.cpp
  src/ground_truth.cpp
  src/level_bake.cpp
  src/lightmap.cpp
  src/material.cpp
  src/probe_file.cpp
  src/probes.cpp
  src/progress.cpp
  src/tiles.cpp
  src/trace_scene.cpp
)
add_library(halogen::bake ALIAS halogen_bake_lib)
target_include_directories(halogen_bake_lib PUBLIC include)
target_link_libraries(halogen_bake_lib PUBLIC halogen::render_data halogen::spu_jobs glm::glm PRIVATE embree nlohmann_json::nlohmann_json PkgConfig::XXHASH)
