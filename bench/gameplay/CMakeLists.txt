# Google Benchmark of the collision world and the player on a ~50k-triangle level: ray casts per
# second (BVH and brute force), capsule sweeps, BVH build, one player tick. Command and
# figures: docs/BENCHMARKS.md ("Collision and player (issue 6)").
add_executable(collision_bench collision_bench.cpp)
target_link_libraries(collision_bench PRIVATE halogen::gameplay benchmark::benchmark)
