# render/data: the renderer's CPU side, without Vulkan. The plain-data frame description and its
# maths (culling, light volumes, cascades, draw trees), asset loading (glTF, scene files,
# procedural boxes, decal sets), images and their comparison (HostImage, idiff-style compare,
# FLIP/PSNR), and the encodings shared with GLSL (shared/*.h). gameplay and scripts link this
# and nothing of the Vulkan backend (the top-level CMakeLists.txt checks it at configure time).
add_library(halogen_render_data
  src/cascades.cpp
  src/culling.cpp
  src/decal_set.cpp
  src/draw_tree.cpp
  src/frame.cpp
  src/frame_json.cpp
  src/gltf_level.cpp
  src/gltf_lights_check.cpp
  src/gltf_loader.cpp
  src/gltf_skins.cpp
  src/gltf_semantics.cpp
  src/gltf_validate.cpp
  src/host_image.cpp
  src/ibl.cpp
  src/srgb.cpp
  src/image_compare.cpp
  src/image_error.cpp
  src/light_volumes.cpp
  src/lightmap_set.cpp
  src/lightmap_texture.cpp
  src/model_cache.cpp
  src/particles.cpp
  src/log.cpp
  src/post.cpp
  src/procedural.cpp
  src/sh.cpp
  src/scene_description.cpp
  src/smoke_scene.cpp
  src/transparent.cpp
)
add_library(halogen::render_data ALIAS halogen_render_data)
target_include_directories(halogen_render_data PUBLIC include)
target_link_libraries(halogen_render_data
  PUBLIC glm::glm
  PRIVATE PkgConfig::OIIO ${SQUISH_LIBRARY} TinyGLTF::TinyGLTF stb nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
# Debian's tinygltf includes <stb_image.h> from /usr/include/stb.
target_include_directories(halogen_render_data PRIVATE /usr/include/stb)
target_compile_definitions(halogen_render_data PRIVATE HALOGEN_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
