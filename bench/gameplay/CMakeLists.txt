# Google Benchmark of gameplay/: skeletal animation and skinning jobs (the Fox instanced to
# ~110k vertices), one worker against every worker. Command and figures: docs/BENCHMARKS.md.
add_executable(skinning_bench skinning_bench.cpp)
target_link_libraries(skinning_bench PRIVATE halogen::gameplay halogen::sandbox benchmark::benchmark)
