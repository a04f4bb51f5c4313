# tests/stability: the numerical stability suite (issue 10, docs/STABILITY.md). Each case pushes
# one numeric path to its edge, prints its measured error and asserts a bound. Vulkan cases run
# under the validation layer like every Vulkan test.
add_executable(stability_tests
  accumulation_test.cpp
  degenerate_geometry_test.cpp
  depth_precision_test.cpp
  far_from_origin_test.cpp
  light_extremes_test.cpp
  non_finite_input_test.cpp
  normal_encoding_test.cpp
  skin_weights_test.cpp
  time_test.cpp)
target_link_libraries(stability_tests PRIVATE halogen::testing halogen::sandbox GTest::gtest_main)
target_compile_definitions(stability_tests PRIVATE HALOGEN_TEST_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replays")
gtest_discover_tests(stability_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS stability)
