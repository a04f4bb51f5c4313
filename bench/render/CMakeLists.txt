add_executable(light_bench light_bench.cpp)
target_link_libraries(light_bench PRIVATE halogen::render halogen::sandbox benchmark::benchmark)

add_executable(shadow_bench shadow_bench.cpp)
target_link_libraries(shadow_bench PRIVATE halogen::gameplay halogen::sandbox benchmark::benchmark)

add_executable(decal_bench decal_bench.cpp)
target_link_libraries(decal_bench PRIVATE halogen::render halogen::sandbox benchmark::benchmark)

# Run time against image error per optimisation knob, against the reference mode (not Google
# Benchmark: each setting is one measurement with its own FLIP; JSON rows of its own).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(halogen_bench_scenes STATIC bench_scenes.cpp)
target_link_libraries(halogen_bench_scenes PUBLIC halogen::render halogen::sandbox)
target_compile_definitions(halogen_bench_scenes PRIVATE HALOGEN_TEST_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replays")

add_executable(error_bench error_bench.cpp error_post.cpp)
target_link_libraries(error_bench PRIVATE halogen_bench_scenes halogen::render halogen::sandbox halogen::bake CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(error_bench PRIVATE HALOGEN_TEST_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replays")

# The talk's comparison: frame time against light count for the five lighting methods.
add_executable(light_scaling_bench light_scaling_bench.cpp)
target_link_libraries(light_scaling_bench PRIVATE halogen::render CLI11::CLI11 nlohmann_json::nlohmann_json)

# Post-processing (issue 23): the colour LUT job's time and error per size, the post passes' GPU time.
add_executable(post_bench post_bench.cpp)
target_link_libraries(post_bench PRIVATE halogen::render halogen::gameplay benchmark::benchmark)

# The particle passes at full, half and quarter resolution (issue 22): GPU time and FLIP.
add_executable(particle_render_bench particle_render_bench.cpp)
target_link_libraries(particle_render_bench PRIVATE halogen::render halogen::gameplay CLI11::CLI11 nlohmann_json::nlohmann_json)

# The forward transparent pass under a large pane (issue 22): the sun's shadow on glass and the
# glass's IBL against the ambient term, GPU time and FLIP.
add_executable(transparent_bench transparent_bench.cpp)
target_link_libraries(transparent_bench PRIVATE halogen::render CLI11::CLI11 nlohmann_json::nlohmann_json)

# The pre-baked light against the ground truth (issue 21): lightmap texel density and form, probe spacing.
add_executable(prebaked_error_bench prebaked_error_bench.cpp)
target_link_libraries(prebaked_error_bench PRIVATE halogen::render halogen::bake CLI11::CLI11 nlohmann_json::nlohmann_json)

# MSAA (issue 24): one sample against four, per pass, each way of lighting the samples.
add_executable(msaa_bench msaa_bench.cpp)
target_link_libraries(msaa_bench PRIVATE halogen_bench_scenes halogen::render CLI11::CLI11 nlohmann_json::nlohmann_json)
