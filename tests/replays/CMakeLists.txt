# tests/replays: every recorded replay here runs under ctest (docs/REPLAYS.md). For NAME.hreplay,
# NAME/ holds its goldens (<tick>_<marker>.png) and checks.json (frame size, thresholds, why).
#   Replay.NAME: halogen_replay check, under the validation layer: every tick's state hash
#     against the recording, every frame marker against its golden; the HTML report of a
#     failure is in <build>/test-output/replays/NAME/index.html.
#   Replay.NAME.Determinism: the same replay with 1 worker, LP_NUM_THREADS=1 and 1 frame in
#     flight, then with 3 workers, LP_NUM_THREADS=2 and 2 frames in flight: the same hash at
#     every tick and byte-identical frames.
# Refresh after a deliberate change: tools/update-goldens.sh (runs halogen_replay update).
file(GLOB replays CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hreplay)
set(tool $<TARGET_FILE:halogen_replay>)
foreach(replay ${replays})
  get_filename_component(name ${replay} NAME_WE)
  add_test(NAME Replay.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../sandbox/expect_success.sh "^passed$" ${tool} check ${replay}
                   --goldens ${CMAKE_CURRENT_SOURCE_DIR}/${name} --report ${CMAKE_BINARY_DIR}/test-output/replays/${name})
  set_tests_properties(Replay.${name} PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS replay)
  add_test(NAME Replay.${name}.Determinism
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh ${tool} ${replay} ${CMAKE_CURRENT_SOURCE_DIR}/${name}
                   ${CMAKE_BINARY_DIR}/test-output/replays/${name}-determinism)
  set_tests_properties(Replay.${name}.Determinism PROPERTIES LABELS replay)
endforeach()

# The stress replay's frames through a graded look with strong film grain and motion blur
# (stress_graded/checks.json names its post file; issue 23): the grain, seeded by the frame
# index, matches goldens recorded in another process, and is byte-identical across the
# determinism matrix. Label `post` too.
add_test(NAME Replay.stress_graded
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../sandbox/expect_success.sh "^passed$" ${tool} check
                 ${CMAKE_CURRENT_SOURCE_DIR}/stress.hreplay --goldens ${CMAKE_CURRENT_SOURCE_DIR}/stress_graded
                 --report ${CMAKE_BINARY_DIR}/test-output/replays/stress_graded)
set_tests_properties(Replay.stress_graded PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS "replay;post")
add_test(NAME Replay.stress_graded.Determinism
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh ${tool} ${CMAKE_CURRENT_SOURCE_DIR}/stress.hreplay
                 ${CMAKE_CURRENT_SOURCE_DIR}/stress_graded ${CMAKE_BINARY_DIR}/test-output/replays/stress_graded-determinism)
set_tests_properties(Replay.stress_graded.Determinism PROPERTIES LABELS "replay;post")

# The check can fail: a golden with a red block painted in is caught, with its report.
add_test(NAME Replay.AWrongGoldenFailsTheCheckWithAReport
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/catches_a_wrong_golden.sh ${tool} ${CMAKE_CURRENT_SOURCE_DIR}/stress.hreplay
                 ${CMAKE_CURRENT_SOURCE_DIR}/stress ${CMAKE_BINARY_DIR}/test-output/replays/wrong-golden)
set_tests_properties(Replay.AWrongGoldenFailsTheCheckWithAReport PROPERTIES LABELS replay)
