# Probe and lightmap bake time against error (docs/BAKING.md "Bake time against error"); JSON rows of their own.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(probe_bench probe_bench.cpp)
target_link_libraries(probe_bench PRIVATE halogen::bake CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(probe_bench PRIVATE HALOGEN_DEFAULT_LEVEL="${PROJECT_SOURCE_DIR}/assets/levels/industrial.json")

# Lightmap bake time against error (docs/BAKING.md "Bake time against error (lightmaps)").
add_executable(lightmap_bench lightmap_bench.cpp)
target_link_libraries(lightmap_bench PRIVATE halogen::bake CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(lightmap_bench PRIVATE HALOGEN_DEFAULT_LEVEL="${PROJECT_SOURCE_DIR}/assets/levels/industrial.json")
