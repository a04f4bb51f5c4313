# tests/bake: the CPU ray tracer. ground_truth_test needs no GPU (answers worked out from the
# geometry, determinism, bad input); raster_comparison_test runs the Vulkan renderer beside it.
add_executable(bake_tests ground_truth_test.cpp lightmap_test.cpp probes_test.cpp transparency_test.cpp)
target_link_libraries(bake_tests PRIVATE halogen::bake GTest::gtest_main)
gtest_discover_tests(bake_tests PROPERTIES LABELS bake)

add_executable(bake_raster_tests raster_comparison_test.cpp)
target_link_libraries(bake_raster_tests PRIVATE halogen::bake halogen::testing GTest::gtest_main)
gtest_discover_tests(bake_raster_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS bake)
target_compile_definitions(bake_raster_tests PRIVATE HALOGEN_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")

# The bake command end to end on a small scene (a temporary copy), and the committed probe file
# of the default level against the level's content hash (cheap: no bake).
add_executable(bake_tool_tests bake_tool_test.cpp)
target_link_libraries(bake_tool_tests PRIVATE halogen::bake GTest::gtest_main)
add_dependencies(bake_tool_tests halogen_bake)
target_compile_definitions(bake_tool_tests PRIVATE
  HALOGEN_BAKE_TOOL="$<TARGET_FILE:halogen_bake>"
  HALOGEN_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(bake_tool_tests PROPERTIES LABELS bake)
