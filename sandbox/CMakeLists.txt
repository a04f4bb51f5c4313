# sandbox/: the playable level and the README's main job (halogen_sandbox).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(halogen_sandbox_lib src/game.cpp src/level.cpp src/smoke.cpp)
add_library(halogen::sandbox ALIAS halogen_sandbox_lib)
target_include_directories(halogen_sandbox_lib PUBLIC include)
target_link_libraries(halogen_sandbox_lib PUBLIC halogen::render halogen::gameplay PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(halogen_sandbox_lib PRIVATE HALOGEN_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(halogen_sandbox src/main.cpp)
target_link_libraries(halogen_sandbox PRIVATE halogen_sandbox_lib CLI11::CLI11)
