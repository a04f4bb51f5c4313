# Google Benchmark targets; each writes JSON with --benchmark_out=FILE --benchmark_out_format=json.
# Figures and the commands that produced them live in docs/BENCHMARKS.md.
find_package(benchmark REQUIRED)

foreach(dir spu_jobs ecs render bake gameplay scripts sandbox)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
