# Google Benchmark of halogen_scripts: the script system's cost per tick for a level of example
# scripts, beside the same number of empty scripts and no scripts. Command: docs/scripts.md.
add_executable(halogen_scripts_bench scripts_bench.cpp)
target_link_libraries(halogen_scripts_bench PRIVATE halogen::scripts benchmark::benchmark)
target_compile_definitions(halogen_scripts_bench PRIVATE HALOGEN_SCRIPTS_LUA_DIR="${PROJECT_SOURCE_DIR}/scripts/lua")
