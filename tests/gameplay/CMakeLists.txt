add_executable(gameplay_tests
  animation_test.cpp
  collision_test.cpp
  extraction_test.cpp
  player_test.cpp
  simulation_test.cpp
  skinned_extraction_test.cpp
  skinned_render_test.cpp
  skinning_test.cpp)
target_link_libraries(gameplay_tests PRIVATE halogen::gameplay halogen::sandbox halogen::testing GTest::gtest_main)
gtest_discover_tests(gameplay_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS gameplay)
