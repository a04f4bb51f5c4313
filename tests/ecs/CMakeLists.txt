# GoogleTest suites of halogen_ecs; each file proves one part (see the test names).
add_executable(halogen_ecs_tests
  entity_allocator_test.cpp
  registry_test.cpp
  view_test.cpp
  group_test.cpp
  change_detection_test.cpp
  command_buffer_test.cpp
  scheduler_test.cpp
)
target_link_libraries(halogen_ecs_tests PRIVATE halogen::ecs GTest::gtest GTest::gtest_main Threads::Threads)
gtest_discover_tests(halogen_ecs_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
