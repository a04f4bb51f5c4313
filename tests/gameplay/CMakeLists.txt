add_executable(gameplay_tests collision_test.cpp extraction_test.cpp player_test.cpp)
target_link_libraries(gameplay_tests PRIVATE halogen::gameplay halogen::testing GTest::gtest_main)
gtest_discover_tests(gameplay_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS gameplay)
