add_executable(gameplay_tests
  animation_test.cpp
  collision_test.cpp
  extraction_test.cpp
  hierarchy_test.cpp
  player_test.cpp
  simulation_test.cpp
  skinned_extraction_test.cpp
  skinned_render_test.cpp
  skinning_test.cpp)
target_link_libraries(gameplay_tests PRIVATE halogen::gameplay halogen::sandbox halogen::testing halogen::testing_process
                                             GTest::gtest_main)
gtest_discover_tests(gameplay_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0" LABELS gameplay)
halogen_golden_tests(gameplay_tests LABELS gameplay TESTS
  VulkanTest.ExtractedFrameRendersTheLevel
  SkinnedRender.FoxMidWalkMatchesGoldenAndDiffersFromTheRestPose)

# The particle system (issue 22): ctest label `particles`. CPU only.
add_executable(particles_tests particles_test.cpp)
target_link_libraries(particles_tests PRIVATE halogen::gameplay GTest::gtest_main)
gtest_discover_tests(particles_tests)
halogen_discovered_labels(particles_tests LABELS gameplay particles)
