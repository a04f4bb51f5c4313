# tests/sandbox: the main executable end to end, including its bad-input behaviour.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
set(sandbox $<TARGET_FILE:halogen_sandbox>)

add_test(NAME Sandbox.HeadlessSmokeRunWritesPng
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "wrote .*frame\\.png" ${sandbox} --headless --frames 2
                 --width 320 --height 180 --out ${CMAKE_BINARY_DIR}/test-output/sandbox)
# README's main command headless: the industrial level from the demo replay, every frame of it.
add_test(NAME Sandbox.DefaultRunPlaysTheDemoReplay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "median .* over 361 frames" ${sandbox}
                 --headless --width 160 --height 90 --frame-every 100 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-demo)
# ... and the run reproduces the replay's recorded state hash at every tick.
set_tests_properties(Sandbox.DefaultRunPlaysTheDemoReplay PROPERTIES ENVIRONMENT
                     "HALOGEN_VALIDATION=1;EXPECT_ALSO=the state matched the recording at all 720 ticks")
add_test(NAME Sandbox.CorruptReplayIsAClearError
         COMMAND ${expect} "error: replay '.*broken.json': not a Halogen replay \\(bad magic\\)" ${sandbox} --headless
                 --replay ${CMAKE_CURRENT_SOURCE_DIR}/broken.json)
set_tests_properties(Sandbox.HeadlessSmokeRunWritesPng PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1")

add_test(NAME Sandbox.NoVulkanDriverIsAClearError
         COMMAND ${CMAKE_COMMAND} -E env VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json
                 ${expect} "error: no Vulkan (driver|device) found" ${sandbox} --headless)
add_test(NAME Sandbox.UnwritableOutputFolderIsAClearError
         COMMAND ${expect} "error: cannot write to output folder '/proc/halogen-unwritable'" ${sandbox} --headless --frames 1 --width 64 --height 64
                 --out /proc/halogen-unwritable)
add_test(NAME Sandbox.UnknownDeviceNameIsAClearError
         COMMAND ${expect} "error: no Vulkan 1.3 device .*matches the name 'no-such-gpu'" ${sandbox} --headless
                 --device no-such-gpu)
add_test(NAME Sandbox.MissingSceneFileIsAClearError
         COMMAND ${expect} "error: glTF '/nonexistent.gltf' does not exist" ${sandbox} --headless
                 --scene /nonexistent.gltf)

# The sandbox's frame loop (ECS systems -> extraction jobs -> renderer) must draw exactly what
# the hand-built smoke frame draws: at full detail (--lod-bias 1e6), as the smoke frame is.
find_program(IDIFF idiff REQUIRED)
add_test(NAME Sandbox.EcsFrameLoopMatchesTheSmokeGolden
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/matches_golden.sh ${PROJECT_SOURCE_DIR}/tests/golden/flighthelmet_sun.png
                 ${CMAKE_BINARY_DIR}/test-output/sandbox-ecs ${sandbox} --headless --frames 2 --width 640 --height 360
                 --scene ${PROJECT_SOURCE_DIR}/assets/gltf/FlightHelmet/FlightHelmet.gltf --lod-bias 1e6)
set_tests_properties(Sandbox.EcsFrameLoopMatchesTheSmokeGolden PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS golden RESOURCE_LOCK sandbox_golden_outputs)
# With its LODs (the default), the FlightHelmet filling most of the view: fewer triangles, and
# the image within a mean FLIP of 0.003 of full detail (docs/BENCHMARKS.md "LODs": 0.0014
# measured; 1-pixel LODs were 0.015).
add_test(NAME Sandbox.LodsDrawFewerTrianglesAndKeepTheSmokeSceneWithinAFlipBound
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lod_within_flip.sh $<TARGET_FILE:halogen_flip>
                 ${PROJECT_SOURCE_DIR}/tests/golden/flighthelmet_sun.png 0.003 ${CMAKE_BINARY_DIR}/test-output/sandbox-lods
                 ${sandbox} --headless --frames 2 --width 640 --height 360
                 --scene ${PROJECT_SOURCE_DIR}/assets/gltf/FlightHelmet/FlightHelmet.gltf)
set_tests_properties(Sandbox.LodsDrawFewerTrianglesAndKeepTheSmokeSceneWithinAFlipBound PROPERTIES
                     ENVIRONMENT "HALOGEN_VALIDATION=1" FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS "sandbox;lod")
add_test(NAME Sandbox.UnknownDeviceInHalogenDeviceEnvIsAClearError
         COMMAND ${CMAKE_COMMAND} -E env HALOGEN_DEVICE=no-such-gpu
                 ${expect} "error: no Vulkan 1.3 device .*matches the name 'no-such-gpu'" ${sandbox} --headless)
add_test(NAME Sandbox.BrokenSceneFileIsAClearError
         COMMAND ${expect} "error: scene '.*broken.json' is not valid JSON" ${sandbox} --headless
                 --scene ${CMAKE_CURRENT_SOURCE_DIR}/broken.json)
# The courtyard scene through the whole loop: the sun's four cascades render (sun_shadow pass
# in the timing line), under the validation layer.
add_test(NAME Sandbox.CourtyardSceneRendersSunCascades
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "sun_shadow (0\\.0[1-9]|0\\.[1-9]|[1-9])[0-9.]* ms" ${sandbox} --headless --frames 1
                 --width 320 --height 180 --scene ${PROJECT_SOURCE_DIR}/assets/scenes/sun_courtyard.json
                 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-courtyard)
set_tests_properties(Sandbox.CourtyardSceneRendersSunCascades PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1")

# MSAA (issue 24): the demo level and replay at 4x, everything it draws (decals, the weapon, the
# glass, particles, post-processing) into the multisampled targets and through the resolves,
# under the validation layer. Where the device has no 4x the run must fail naming its counts.
add_test(NAME Sandbox.DemoLevelAt4xMsaaRendersThroughTheResolves
         COMMAND sh -c "if ${sandbox} --headless --frames 1 --width 16 --height 16 --msaa 4 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-msaa-probe 2>&1 | grep -q 'samples; device'; then echo 'no 4x: skipped'; exit 0; fi; ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh 'accumulation_resolve [0-9.]+ ms' ${sandbox} --headless --msaa 4 --frames 40 --width 240 --height 136 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-msaa")
set_tests_properties(Sandbox.DemoLevelAt4xMsaaRendersThroughTheResolves PROPERTIES
                     ENVIRONMENT "HALOGEN_VALIDATION=1;EXPECT_ALSO=gbuffer_resolve [0-9.]+ ms" LABELS "sandbox;msaa")

# --msaa auto (MSAA's default from measurement): a budget no frame fits keeps one sample and
# measures no other count; a budget every frame fits takes the device's largest count up to 8
# (4 on lavapipe; where the device has only 1x, 1), recorded in summary.json.
add_test(NAME Sandbox.MsaaAutoTakesTheMostSamplesWhoseFrameFitsTheBudget
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/msaa_auto.sh ${sandbox} ${CMAKE_BINARY_DIR}/test-output/sandbox-msaa-auto)
set_tests_properties(Sandbox.MsaaAutoTakesTheMostSamplesWhoseFrameFitsTheBudget PROPERTIES
                     ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS "sandbox;msaa")

# ... and its golden at 4x: the industrial level's ten frames (decals, the weapon, glass, the
# Foxes, particles, post-processing) through the multisampled targets (skipped without 4x).
add_test(NAME Sandbox.IndustrialLevelAt4xMsaaMatchesGolden
         COMMAND sh -c "if ${sandbox} --headless --frames 1 --width 16 --height 16 --msaa 4 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-msaa-probe2 2>&1 | grep -q 'samples; device'; then echo 'no 4x: skipped'; exit 0; fi; ${CMAKE_CURRENT_SOURCE_DIR}/matches_golden.sh ${PROJECT_SOURCE_DIR}/tests/golden/sandbox_industrial_320x180_msaa4.png ${CMAKE_BINARY_DIR}/test-output/sandbox-industrial-msaa ${sandbox} --headless --frames 10 --width 320 --height 180 --msaa 4 --scene ${PROJECT_SOURCE_DIR}/assets/levels/industrial.json")
set_tests_properties(Sandbox.IndustrialLevelAt4xMsaaMatchesGolden PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS "golden;msaa" RESOURCE_LOCK sandbox_golden_outputs)

# The industrial level (assets/levels/industrial.json) through the whole loop, headless: ten
# frames at 30 fps (20 simulation ticks: the Foxes and drone lights have moved), golden-checked.
set(level ${PROJECT_SOURCE_DIR}/assets/levels/industrial.json)
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME Sandbox.IndustrialLevelHeadlessMatchesGolden
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/matches_golden.sh ${PROJECT_SOURCE_DIR}/tests/golden/sandbox_industrial_320x180.png
                 ${CMAKE_BINARY_DIR}/test-output/sandbox-industrial ${sandbox} --headless --frames 10 --width 320 --height 180
                 --scene ${level})
set_tests_properties(Sandbox.IndustrialLevelHeadlessMatchesGolden PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS golden RESOURCE_LOCK sandbox_golden_outputs)
# The same frames graded by the level's post-processing file (assets/levels/industrial.post.json:
# exposure, Reinhard, bloom, depth-blended colour correction, grain, motion blur), issue 23.
add_test(NAME Sandbox.IndustrialLevelGradedByItsPostFileMatchesGolden
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/matches_golden.sh ${PROJECT_SOURCE_DIR}/tests/golden/sandbox_industrial_graded_320x180.png
                 ${CMAKE_BINARY_DIR}/test-output/sandbox-industrial-graded ${sandbox} --headless --frames 10 --width 320
                 --height 180 --scene ${level} --post ${PROJECT_SOURCE_DIR}/assets/levels/industrial.post.json)
set_tests_properties(Sandbox.IndustrialLevelGradedByItsPostFileMatchesGolden PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS "golden;post" RESOURCE_LOCK sandbox_golden_outputs)
# Film grain reproduces bit for bit in separate processes (issue 23): the level graded by its
# post file, every frame written, with 1 worker / LP_NUM_THREADS=1 / 1 frame in flight against 3
# workers / LP_NUM_THREADS=3 / 2 frames in flight, and differing from the same run without grain.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Sandbox.FilmGrainReproducesAcrossProcessesWorkerCountsAndLavapipeThreads
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/grain_reproduces.py ${sandbox} ${level}
                 ${PROJECT_SOURCE_DIR}/assets/levels/industrial.post.json ${CMAKE_BINARY_DIR}/test-output/sandbox-grain)
set_tests_properties(Sandbox.FilmGrainReproducesAcrossProcessesWorkerCountsAndLavapipeThreads PROPERTIES
                     ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS "sandbox;post")
# The same frames in a real window under Xvfb (overlay off so the image is comparable), resized
# up and back on the way: the window's last image must match the headless golden; the window
# then closes cleanly. A second run
# with the overlay on must also be free of validation messages.
add_test(NAME Sandbox.WindowModeDrawsTheHeadlessFramesAndClosesCleanly
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/window_matches_golden.sh
                 ${PROJECT_SOURCE_DIR}/tests/golden/sandbox_industrial_320x180.png
                 ${CMAKE_BINARY_DIR}/test-output/sandbox-window.png ${sandbox} --validation --no-overlay
                 --window-frames 10 --resize-test --target-frame-ms 0 --width 320 --height 180 --scene ${level})
set_tests_properties(Sandbox.WindowModeDrawsTheHeadlessFramesAndClosesCleanly PROPERTIES
                     LABELS golden RESOURCE_LOCK sandbox_golden_outputs)
add_test(NAME Sandbox.WindowModeWithTheDebugOverlayRunsCleanly
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "window closed"
                 ${sandbox} --validation --window-frames 6 --resize-test --width 640 --height 360 --scene ${level})

# The game without rendering: the demo replay, determinism, replay files.
add_executable(sandbox_tests game_test.cpp replay_test.cpp baked_light_test.cpp dynamic_resolution_test.cpp)
target_link_libraries(sandbox_tests PRIVATE halogen::sandbox halogen::bake halogen::testing halogen::testing_process GTest::gtest_main)
target_compile_definitions(sandbox_tests PRIVATE HALOGEN_TEST_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replays")
# Suites named Hostile* (issue 25) carry the label sandbox_hostile (`-L hostile`, `-L sandbox`).
gtest_discover_tests(sandbox_tests TEST_FILTER "-Hostile*" PROPERTIES LABELS sandbox)
gtest_discover_tests(sandbox_tests TEST_FILTER "Hostile*" PROPERTIES LABELS sandbox_hostile)

# Building a level (issue 22, ctest label `levels`): a level from one glTF (its hierarchy, lights
# and extras; bad ones named) and hot reload driven headless (gltf_level_test.cpp,
# level_reload_test.cpp); the example glTF level is its generator's output and valid for the
# Khronos glTF-Validator; the sandbox renders it headless under the validation layer.
find_package(nlohmann_json REQUIRED)
add_executable(sandbox_level_tests gltf_level_test.cpp level_reload_test.cpp)
target_link_libraries(sandbox_level_tests PRIVATE halogen::sandbox nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(sandbox_level_tests)
halogen_discovered_labels(sandbox_level_tests LABELS sandbox levels)
add_test(NAME Levels.ExampleGltfLevelIsItsGeneratorsOutputAndValid
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/example_gltf_level.py
                 ${PROJECT_SOURCE_DIR}/tools/make_gltf_level.py ${PROJECT_SOURCE_DIR}/tools/gltf-validator
                 ${PROJECT_SOURCE_DIR}/assets/levels ${CMAKE_BINARY_DIR}/test-output/gltf-level-generated)
add_test(NAME Levels.SandboxRendersTheExampleGltfLevelHeadless
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "wrote .*frame\\.png" ${sandbox} --headless --frames 20
                 --frame-every 10 --width 320 --height 180 --scene ${PROJECT_SOURCE_DIR}/assets/levels/blockout.json
                 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-blockout)
# Hot reload in a window: a broken save is reported and the level runs on, the fix goes in.
add_test(NAME Levels.WindowModeReportsABrokenEditAndReloadsTheFix
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/window_hot_reload.sh
                 ${PROJECT_SOURCE_DIR}/assets/levels ${CMAKE_BINARY_DIR}/test-output/window-hot-reload ${sandbox}
                 --validation --window-frames 600 --reload-every 1 --width 160 --height 90)
set_tests_properties(Levels.WindowModeReportsABrokenEditAndReloadsTheFix PROPERTIES LABELS "sandbox;levels" TIMEOUT 600)
set_tests_properties(Levels.ExampleGltfLevelIsItsGeneratorsOutputAndValid PROPERTIES LABELS "levels")
set_tests_properties(Levels.SandboxRendersTheExampleGltfLevelHeadless PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     LABELS "sandbox;levels")

# The debug overlay's toggles, driven in a headless Dear ImGui context, change what the next
# frame records (overlay_test.cpp). A binary of its own: it renders on the device, and
# tools/sanitize.sh runs sandbox_tests under LeakSanitizer, which lavapipe's module fails.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_executable(sandbox_overlay_tests overlay_test.cpp)
target_link_libraries(sandbox_overlay_tests PRIVATE halogen::sandbox halogen::testing PkgConfig::IMGUI GTest::gtest_main)
gtest_discover_tests(sandbox_overlay_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1" LABELS sandbox)

# Dynamic resolution in a window (issue 19): a target no frame can meet scales the render down
# (the upscale pass blits it onto the window, the overlay drawn at the window's size), under the
# validation layer; the run reports the changes it made.
add_test(NAME Sandbox.WindowModeDynamicResolutionScalesTheRenderDownCleanly
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh
                 "dynamic resolution: [1-9][0-9]* changes, last scale 0\\.[0-9]+ \\(render [0-9]+x[0-9]+\\)"
                 ${sandbox} --validation --window-frames 40 --target-frame-ms 0.5 --width 640 --height 360 --scene ${level})
set_tests_properties(Sandbox.WindowModeDynamicResolutionScalesTheRenderDownCleanly PROPERTIES LABELS "sandbox;dynres")

# A replay played in a window drives the same simulation as headless: after 60 frames at 30 fps
# (118 ticks) its state hash has matched the recording at every tick.
add_test(NAME Sandbox.WindowModePlaysAReplayMatchingItsRecordedHashes
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh
                 "state matched the recording at all 118 ticks" ${sandbox} --validation --no-overlay --window-frames 60
                 --width 320 --height 180 --replay ${PROJECT_SOURCE_DIR}/tests/replays/stress.hreplay)

# --record writes inputs and state hashes; --replay of that file matches it at every tick.
add_test(NAME Sandbox.ARecordedRunReplaysMatchingItsHashes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_then_replay.sh ${sandbox} ${CMAKE_BINARY_DIR}/test-output/sandbox-record)

# The demo replay under synchronization validation (label sync): no hazard in any frame.
add_test(NAME Sandbox.DemoReplayIsCleanUnderSynchronizationValidation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_success.sh "median .* over 361 frames" ${sandbox}
                 --headless --width 160 --height 90 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-sync)
set_tests_properties(Sandbox.DemoReplayIsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "sandbox;sync")

# The soak (issue 25): the demo replay looped for 600 frames at 160x90 (shots spawn decals and
# impact lights, the level's scripts run), sampled every 40 frames; soak_check.py asserts the
# live Vulkan objects stay put after warm-up and resident memory stays flat (frame time is
# printed, not checked: a timed test on a shared machine fails for the machine's reasons). The
# 10,000-frame run is in docs/BENCHMARKS.md ("Soak").
add_test(NAME Sandbox.LoopedDemoSoakLeaksNothing
         COMMAND sh -c "$<TARGET_FILE:halogen_sandbox> --headless --width 160 --height 90 --frames 600 --loop-replay --soak-every 40 --out ${CMAKE_BINARY_DIR}/test-output/sandbox-soak > /dev/null && ${CMAKE_CURRENT_SOURCE_DIR}/soak_check.py ${CMAKE_BINARY_DIR}/test-output/sandbox-soak/soak.json")
set_tests_properties(Sandbox.LoopedDemoSoakLeaksNothing PROPERTIES LABELS "sandbox;hostile" TIMEOUT 1200)

# README's headless outputs: frame.json, stats.json, summary.json and frame.png of a run on the
# helmet room, checked against each other and against the scene file (headless_outputs.py).
add_test(NAME Sandbox.HeadlessOutputsDescribeTheFrameTheRunRendered
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/headless_outputs.py ${sandbox}
                 ${PROJECT_SOURCE_DIR}/assets/scenes/helmet_room.json ${CMAKE_BINARY_DIR}/test-output/sandbox-outputs)
set_tests_properties(Sandbox.HeadlessOutputsDescribeTheFrameTheRunRendered PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     FAIL_REGULAR_EXPRESSION "vulkan validation" LABELS sandbox)

# A Fox walking from red into blue probe light (issue 21): label `ibl`.
add_executable(sandbox_ibl_tests fox_ibl_test.cpp)
target_link_libraries(sandbox_ibl_tests PRIVATE halogen::sandbox GTest::gtest_main)
gtest_discover_tests(sandbox_ibl_tests PROPERTIES LABELS "sandbox;ibl")
