# GoogleTest suites of halogen::spu_jobs. Every test is registered as spu_jobs.<Suite>.<Test>
# so `ctest -R spu_jobs` selects exactly these.
add_executable(spu_jobs_tests
  scheduler_test.cpp
  parallel_test.cpp
  errors_test.cpp
  stress_test.cpp
  frame_pipeline_test.cpp
  kernels_test.cpp)
target_link_libraries(spu_jobs_tests PRIVATE halogen::spu_jobs GTest::gtest_main)
target_include_directories(spu_jobs_tests PRIVATE ${CMAKE_SOURCE_DIR}/bench/spu_jobs)
gtest_discover_tests(spu_jobs_tests TEST_PREFIX spu_jobs. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60)

# Own binary: it replaces global operator new/delete to count allocations.
add_executable(spu_jobs_alloc_tests no_allocation_test.cpp)
target_link_libraries(spu_jobs_alloc_tests PRIVATE halogen::spu_jobs GTest::gtest_main)
gtest_discover_tests(spu_jobs_alloc_tests TEST_PREFIX spu_jobs. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60)
