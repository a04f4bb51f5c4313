# Google Benchmark of replays: simulation speed with and without frame capture (docs/BENCHMARKS.md).
add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE halogen::sandbox benchmark::benchmark)
target_compile_definitions(replay_bench PRIVATE HALOGEN_TEST_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replays")

# The pre-baked light on the device (issue 21): the geometry pass with and without lightmaps and IBL.
add_executable(prebaked_bench prebaked_bench.cpp)
target_link_libraries(prebaked_bench PRIVATE halogen::sandbox benchmark::benchmark)

# The display list's order (issue 19): the geometry pass in the objects' order and nearest first.
add_executable(draw_order_bench draw_order_bench.cpp)
target_link_libraries(draw_order_bench PRIVATE halogen::sandbox benchmark::benchmark)
