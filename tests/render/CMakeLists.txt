# tests/render: the Vulkan backend. Every Vulkan test runs with the validation layer and fails
# on any error it reports (halogen::testing::VulkanTest).
find_package(nlohmann_json REQUIRED)

add_executable(render_tests
  context_test.cpp
  encoding_test.cpp
  gltf_loader_test.cpp
  pipeline_cache_test.cpp
  smoke_golden_test.cpp)
target_link_libraries(render_tests PRIVATE halogen::testing halogen::sandbox nlohmann_json::nlohmann_json
                                           GTest::gtest_main)
gtest_discover_tests(render_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS render)
