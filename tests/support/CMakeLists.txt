# tests/support: the golden-image harness and the Vulkan test fixture, shared by all suites.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_library(halogen_testing golden.cpp vulkan_test.cpp)
add_library(halogen::testing ALIAS halogen_testing)
target_include_directories(halogen_testing PUBLIC include)
target_link_libraries(halogen_testing PUBLIC halogen::render GTest::gtest PRIVATE PkgConfig::OIIO)
target_compile_definitions(halogen_testing PRIVATE
  HALOGEN_DEFAULT_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  HALOGEN_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")

add_executable(golden_compare_test golden_compare_test.cpp)
target_link_libraries(golden_compare_test PRIVATE halogen::testing GTest::gtest_main)
gtest_discover_tests(golden_compare_test)

# Determinism across processes (second_process.h): CPU only, so the script and gameplay suites
# can link it without Vulkan.
add_library(halogen_testing_process second_process.cpp)
add_library(halogen::testing_process ALIAS halogen_testing_process)
target_include_directories(halogen_testing_process PUBLIC include)
target_link_libraries(halogen_testing_process PUBLIC GTest::gtest)
