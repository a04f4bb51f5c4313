# Google Benchmark of halogen_ecs: iteration over 1M entities (1-3 components) and 1M
# create/destroy, each beside a plain struct-of-arrays baseline. Command: docs/ecs.md.
add_executable(halogen_ecs_bench ecs_bench.cpp)
target_link_libraries(halogen_ecs_bench PRIVATE halogen::ecs benchmark::benchmark)
