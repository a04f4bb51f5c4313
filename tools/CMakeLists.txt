# tools/: programs that make project assets, and halogen_flip. halogen_decal_textures is the image-making code of
# halogen_make_decal_textures, a library so that tests can check the committed PNGs against it (procedural_noise.h:
# the noise both texture generators share).
add_library(halogen_decal_textures STATIC decal_textures.cpp)
add_library(halogen::decal_textures ALIAS halogen_decal_textures)
target_include_directories(halogen_decal_textures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(halogen_decal_textures PUBLIC halogen::render_data)

add_executable(halogen_make_decal_textures make_decal_textures.cpp)
target_link_libraries(halogen_make_decal_textures PRIVATE halogen::decal_textures)

# The level's tiling materials (concrete, painted blocks, steel plate, planks) from
# assets/textures/level_textures.json; a library for the same reason as the decals'.
find_package(nlohmann_json REQUIRED)
add_library(halogen_level_textures STATIC level_textures.cpp)
add_library(halogen::level_textures ALIAS halogen_level_textures)
target_include_directories(halogen_level_textures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(halogen_level_textures PUBLIC halogen::render_data PRIVATE nlohmann_json::nlohmann_json)

add_executable(halogen_make_level_textures make_level_textures.cpp)
target_link_libraries(halogen_make_level_textures PRIVATE halogen::level_textures)

# halogen_flip: the image error between two images (render/image_error.h).
find_package(CLI11 REQUIRED)
add_executable(halogen_flip flip.cpp)
target_link_libraries(halogen_flip PRIVATE halogen::render_data CLI11::CLI11)

# halogen_bake: a level's SH light probes, cached next to it by content hash (docs/BAKING.md).
add_executable(halogen_bake bake_level.cpp)
target_link_libraries(halogen_bake PRIVATE halogen::bake CLI11::CLI11)
# halogen_gltf_check: would Halogen load these glTF files, and if not, why (one line each).
add_executable(halogen_gltf_check gltf_check.cpp)
target_link_libraries(halogen_gltf_check PRIVATE halogen::render_data)
