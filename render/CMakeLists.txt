# render/: the Vulkan backend (halogen::render) over its CPU side, render/data (halogen::render_data:
# frame description, assets, image comparison; no Vulkan). Depends on no other Halogen library.
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
# Debian 12's OpenImageIO CMake config names /usr/include/opencv4 even without OpenCV installed;
# its pkg-config file is correct, so use that.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# BC3 lightmaps. Debian's libsquish.pc names an include folder that does not exist (/include):
# the library and its header are in the default paths.
find_library(SQUISH_LIBRARY squish REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(glfw3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(meshoptimizer REQUIRED)

add_subdirectory(data)

add_library(halogen_render
  src/context.cpp
  src/deferred_renderer.cpp
  src/frame_graph.cpp
  src/gpu_resources.cpp
  src/gpu_scene.cpp
  src/gpu_lightmaps.cpp
  src/pipeline_cache.cpp
  src/pipelines.cpp
  src/vk_check.cpp
  src/window.cpp
  # The pass modules over their shared frame resources (src/passes/core.h).
  src/passes/capture_pass.cpp
  src/passes/upscale_pass.cpp
  src/passes/core.cpp
  src/passes/decal_pass.cpp
  src/passes/forward_lights.cpp
  src/passes/geometry_pass.cpp
  src/passes/light_list.cpp
  src/passes/lighting_pass.cpp
  src/passes/post_pass.cpp
  src/passes/prebaked_light.cpp
  src/passes/shadow_maps.cpp
  src/passes/sun.cpp
  src/passes/tiled_lights.cpp
  src/passes/msaa_pass.cpp
  src/passes/particle_pass.cpp
  src/passes/transparent_pass.cpp
  src/passes/volume_lights.cpp
)
add_library(halogen::render ALIAS halogen_render)
target_include_directories(halogen_render PUBLIC include PRIVATE src)
target_link_libraries(halogen_render
  PUBLIC halogen::render_data Vulkan::Vulkan glm::glm
  PRIVATE glfw)

set(HALOGEN_SHADER_OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders)
file(GLOB halogen_shader_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert
     ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
halogen_add_shaders(halogen_shaders
  OUTPUT_DIR ${HALOGEN_SHADER_OUTPUT_DIR}
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR}/data/include
               ${CMAKE_CURRENT_SOURCE_DIR}/data/include/halogen/render/shared
  SOURCES ${halogen_shader_sources})
add_dependencies(halogen_render halogen_shaders)
target_compile_definitions(halogen_render PRIVATE HALOGEN_DEFAULT_SHADER_DIR="${HALOGEN_SHADER_OUTPUT_DIR}")
