# Probe bake time against error (docs/BAKING.md "Bake time against error"); JSON rows of its own.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(probe_bench probe_bench.cpp)
target_link_libraries(probe_bench PRIVATE halogen::bake CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(probe_bench PRIVATE HALOGEN_DEFAULT_LEVEL="${PROJECT_SOURCE_DIR}/assets/levels/industrial.json")
