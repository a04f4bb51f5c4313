# GoogleTest suites of halogen_scripts: the bindings, the sandbox, hot reload, timers and
# determinism, and the example scripts in scripts/lua/. No GPU needed.
add_executable(scripts_tests
  api_test.cpp
  sandbox_test.cpp
  reload_test.cpp
  timer_test.cpp
  examples_test.cpp
  hostile_test.cpp
  limits_test.cpp
  post_api_test.cpp
  particle_api_test.cpp
  hierarchy_api_test.cpp
  probe_api_test.cpp
  coroutine_budget_test.cpp)
target_link_libraries(scripts_tests PRIVATE halogen::scripts halogen::gameplay halogen::testing_process GTest::gtest
                                            GTest::gtest_main)
target_compile_definitions(scripts_tests PRIVATE HALOGEN_SCRIPTS_LUA_DIR="${PROJECT_SOURCE_DIR}/scripts/lua")
# Suites named Hostile* (issue 25) carry the label scripts_hostile: `ctest -L hostile` and
# `ctest -L scripts` both select them (a list of labels does not survive gtest discovery).
gtest_discover_tests(scripts_tests TEST_PREFIX "scripts." TEST_FILTER "-Hostile*" DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120 LABELS scripts)
gtest_discover_tests(scripts_tests TEST_PREFIX "scripts." TEST_FILTER "Hostile*" DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 120 LABELS scripts_hostile)
