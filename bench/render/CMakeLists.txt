add_executable(light_bench light_bench.cpp)
target_link_libraries(light_bench PRIVATE halogen::render halogen::sandbox benchmark::benchmark)

add_executable(shadow_bench shadow_bench.cpp)
target_link_libraries(shadow_bench PRIVATE halogen::gameplay halogen::sandbox benchmark::benchmark)

add_executable(decal_bench decal_bench.cpp)
target_link_libraries(decal_bench PRIVATE halogen::render halogen::sandbox benchmark::benchmark)
