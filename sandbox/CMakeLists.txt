# sandbox/: the playable level and the README's main job (halogen_sandbox).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Dear ImGui (libimgui-dev 1.86) ships its GLFW and Vulkan backends as example sources: built
# here as a third-party library, without our warning flags.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
find_package(Vulkan REQUIRED)
set(imgui_backends /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${imgui_backends}/imgui_impl_vulkan.cpp OR NOT EXISTS ${imgui_backends}/imgui_impl_glfw.cpp)
  message(FATAL_ERROR "Dear ImGui's GLFW/Vulkan backend sources are missing from ${imgui_backends}: "
                      "reinstall libimgui-dev (apt-get install --reinstall libimgui-dev); an image that "
                      "excludes /usr/share/doc from packages (dpkg path-exclude) must keep this folder")
endif()
add_library(halogen_imgui_backends STATIC ${imgui_backends}/imgui_impl_glfw.cpp ${imgui_backends}/imgui_impl_vulkan.cpp)
target_include_directories(halogen_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(halogen_imgui_backends PUBLIC PkgConfig::IMGUI glfw Vulkan::Vulkan)
target_compile_options(halogen_imgui_backends PRIVATE -w)

pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
add_library(halogen_sandbox_lib src/autopilot.cpp src/debug_overlay.cpp src/game.cpp src/level.cpp src/level_reload.cpp src/dynamic_resolution.cpp
            src/replay.cpp
            src/replay_runner.cpp src/state_hash.cpp)
add_library(halogen::sandbox ALIAS halogen_sandbox_lib)
target_include_directories(halogen_sandbox_lib PUBLIC include)
target_link_libraries(halogen_sandbox_lib PUBLIC halogen::render halogen::gameplay halogen::scripts
                      PRIVATE halogen::bake nlohmann_json::nlohmann_json halogen_imgui_backends PkgConfig::XXHASH)

add_executable(halogen_sandbox src/main.cpp src/app.cpp)
target_link_libraries(halogen_sandbox PRIVATE halogen_sandbox_lib CLI11::CLI11 glfw)

# halogen_replay: record, inspect and check replays (docs/REPLAYS.md); tests/replays runs it.
add_executable(halogen_replay src/replay_tool.cpp)
target_link_libraries(halogen_replay PRIVATE halogen_sandbox_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
