# Google Benchmark of gameplay/: skeletal animation and skinning jobs (the Fox instanced to
# ~110k vertices), one worker against every worker; the collision world and the player on a
# ~50k-triangle level (ray casts, sweeps, BVH build, one player tick); the extraction jobs on a
# 10k-object field; the particle system at 10k and 100k live particles. Commands and figures:
# docs/BENCHMARKS.md.
add_executable(skinning_bench skinning_bench.cpp)
target_link_libraries(skinning_bench PRIVATE halogen::gameplay halogen::sandbox benchmark::benchmark)
add_executable(collision_bench collision_bench.cpp)
target_link_libraries(collision_bench PRIVATE halogen::gameplay benchmark::benchmark)
add_executable(extraction_bench extraction_bench.cpp)
target_link_libraries(extraction_bench PRIVATE halogen::gameplay benchmark::benchmark)
add_executable(particle_bench particle_bench.cpp)
target_link_libraries(particle_bench PRIVATE halogen::gameplay benchmark::benchmark)

# The IBL job (issue 21): per object, with 1 and 2 workers; one object's map on one thread.
add_executable(ibl_bench ibl_bench.cpp)
target_link_libraries(ibl_bench PRIVATE halogen::gameplay benchmark::benchmark)
