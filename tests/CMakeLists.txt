# Tests mirror the tree: tests/<library>/ holds the suites of <library>.
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(dir support spu_jobs ecs render bake gameplay scripts sandbox replays stability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# libFuzzer harnesses: only in a clang build configured with -DHALOGEN_FUZZ=ON (tools/sanitize.sh).
if(HALOGEN_FUZZ)
  add_subdirectory(fuzz)
endif()
