# tests/render: the Vulkan backend. Every Vulkan test runs with the validation layer and fails
# on any error it reports (halogen::testing::VulkanTest).
find_package(nlohmann_json REQUIRED)

add_executable(render_tests
  cascades_test.cpp
  context_test.cpp
  decal_set_test.cpp
  draw_tree_test.cpp
  encoding_test.cpp
  frame_graph_test.cpp
  frames_in_flight_test.cpp
  image_error_test.cpp
  lights_test.cpp
  light_claims_test.cpp
  lighting_methods_test.cpp
  scene_description_test.cpp
  scene_materials_test.cpp
  level_textures_test.cpp
  model_cache_test.cpp
  shadow_test.cpp
  sun_shadow_test.cpp
  gltf_loader_test.cpp
  gltf_skin_test.cpp
  pipeline_cache_test.cpp
  reference_mode_test.cpp
  smoke_golden_test.cpp
  decal_weapon_test.cpp)
target_link_libraries(render_tests PRIVATE halogen::testing nlohmann_json::nlohmann_json
                                           GTest::gtest_main)
# The frame graph test's own pass shader, beside the renderer's (the pipelines load from there).
halogen_add_shaders(render_test_shaders OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/shaders/tint.frag)
add_dependencies(render_tests render_test_shaders)
# decal_set_test.cpp and level_textures_test.cpp check assets/decals/ and assets/textures/
# against the generators' image code.
target_link_libraries(render_tests PRIVATE halogen::decal_textures halogen::level_textures)
gtest_discover_tests(render_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0" LABELS render)
# The tests that compare against tests/golden (label `golden`, see tests/CMakeLists.txt).
halogen_golden_tests(render_tests LABELS render TESTS
  VulkanTest.GridOf64SmallPointLightsOverAFloorMatchesGolden
  VulkanTest.GridOf64SmallPointLightsAt1280x720MatchesGolden
  VulkanTest.FlightHelmetUnderPointSpotAndSunMatchesGolden
  VulkanTest.CornellBoxLitByPointSpotAndSunMatchesGolden
  VulkanTest.CameraInsideALightVolumeStillLightsTheScene
  VulkanTest.FlightHelmetLitBySunMatchesGolden
  VulkanTest.SpotLightCastsABoxShadowOntoTheFloorMatchingGolden
  VulkanTest.ShadowFadesWithDistanceAtThreeDistancesMatchingGoldens
  VulkanTest.CornellBoxSpotAndPointShadowsMatchGolden
  VulkanTest.PointLightCastsCubeShadowsInTheSameMapMatchingGolden
  VulkanTest.SunOverABoxFieldWithFourCascadesMatchesGoldens
  VulkanTest.EachDecalKindOnAWallUnderAMovingLightMatchesGoldens
  VulkanTest.WeaponPressedIntoAWallLitByFlashlightAndPointLightMatchesGolden)

# Window mode needs a display: under ctest it runs inside xvfb-run (package xvfb), with openbox
# managing it (with_window_manager.sh; package openbox) so that minimising really minimises, and
# the test requires that it does.
find_package(glfw3 REQUIRED)
add_executable(window_test window_test.cpp)
target_link_libraries(window_test PRIVATE halogen::testing glfw GTest::gtest_main)
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME Window.DrawsResizesMinimisesAndCloses
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" ${CMAKE_CURRENT_SOURCE_DIR}/with_window_manager.sh
                 $<TARGET_FILE:window_test>)
set_tests_properties(Window.DrawsResizesMinimisesAndCloses PROPERTIES LABELS render FAIL_REGULAR_EXPRESSION "SKIPPED|vulkan validation")

# Frames must not depend on lavapipe's thread count: Goldens.HoldWithOneLavapipeThread
# (tests/CMakeLists.txt) reruns every test labelled `golden` with LP_NUM_THREADS=1.

# Synchronization validation (the layer's hazard tracking; the barriers are the frame graph's):
# the goldens and the frame graph's own tests, every hazard an error that fails the test.
add_test(NAME Render.GoldensAreCleanUnderSynchronizationValidation
         COMMAND render_tests --gtest_filter=*Golden*:*FrameGraph*:*FramesInFlight*:*CameraInsideALightVolume*:*LightingMethod*)
set_tests_properties(Render.GoldensAreCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")
# Hostile glTF files (issue 25): strict refusals and lenient loads, CPU only (no device).
add_executable(gltf_hostile_tests gltf_hostile_test.cpp)
target_link_libraries(gltf_hostile_tests PRIVATE halogen::render_data nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(gltf_hostile_tests PRIVATE HALOGEN_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(gltf_hostile_tests TEST_PREFIX "render." PROPERTIES LABELS render_hostile)


# The Khronos glTF-Validator as oracle: mutants of the sample assets that it calls an error are
# refused by strict mode (tests/render/gltf_oracle.py; the validator is installed into
# tools/gltf-validator by tools/install-deps.sh).
find_program(NODE_EXECUTABLE node REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Gltf.StrictModeRefusesEveryMutantTheKhronosValidatorCallsAnError
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gltf_oracle.py $<TARGET_FILE:halogen_gltf_check>
                 ${PROJECT_SOURCE_DIR}/tools/gltf-validator ${PROJECT_SOURCE_DIR}/assets
                 ${CMAKE_BINARY_DIR}/test-output/gltf-oracle)
set_tests_properties(Gltf.StrictModeRefusesEveryMutantTheKhronosValidatorCallsAnError PROPERTIES
                     LABELS "render;hostile" TIMEOUT 600)

# Post-processing (issue 23): ctest label `post`. The CPU side (curves, LUTs, the LUT job, the
# scene file's "post") and the device side (what the post passes write, their passes, goldens).
add_executable(post_tests post_lut_test.cpp post_test.cpp post_motion_test.cpp)
target_link_libraries(post_tests PRIVATE halogen::testing halogen::gameplay GTest::gtest_main)
gtest_discover_tests(post_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(post_tests LABELS render post)
halogen_golden_tests(post_tests LABELS render post TESTS
  PostGolden.ToneMappedSceneMatchesGolden
  PostGolden.BloomedSceneMatchesGolden
  PostGolden.DepthGradedSceneMatchesGolden
  PostGolden.FilmGrainOfFrameSevenMatchesGolden
  PostGolden.LensReflectionsOfTheGlowingBoxMatchGolden
  PostMotion.CameraTurningPastAMovingBoxAndAStillGunMatchesGolden
  PostDof.FocusOnTheNearBoxMatchesGolden)
add_test(NAME Post.IsCleanUnderSynchronizationValidation COMMAND post_tests --gtest_filter=PostRender.*:PostGolden.*:PostMotion.*:PostDof.*)
set_tests_properties(Post.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;post;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")

# The forward transparent pass (issue 22): ctest label `transparent`. The light pick and the
# order on the CPU, the scene file's "opacity", extraction's transparent list, and the pass on
# the device (goldens).
add_executable(transparent_tests transparent_test.cpp transparent_extraction_test.cpp)
target_link_libraries(transparent_tests PRIVATE halogen::testing halogen::gameplay GTest::gtest_main)
gtest_discover_tests(transparent_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(transparent_tests LABELS render transparent)
halogen_golden_tests(transparent_tests LABELS render transparent TESTS
  VulkanTest.GlassInFrontOfALitWallTintsWhatIsBehindItAndMatchesGolden
  VulkanTest.ThreeOverlappingPanesAreSortedRightFromBothSides)
add_test(NAME Transparent.IsCleanUnderSynchronizationValidation COMMAND transparent_tests --gtest_filter=VulkanTest.*)
set_tests_properties(Transparent.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;transparent;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")

# Particles drawn (issue 22): ctest label `particles`. The per-vertex light, the atlas and the
# quads on the CPU; extraction's batches and their order, the same for 1 and 4 workers; the
# particle passes on the device (goldens at three times, low resolution within a FLIP bound).
add_executable(particle_render_tests particle_test.cpp)
target_link_libraries(particle_render_tests PRIVATE halogen::testing halogen::gameplay GTest::gtest_main)
gtest_discover_tests(particle_render_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(particle_render_tests LABELS render particles)
halogen_golden_tests(particle_render_tests LABELS render particles TESTS
  VulkanTest.AnEmitterAtAFixedSeedMatchesItsGoldenAtThreeTimes)
add_test(NAME Particles.IsCleanUnderSynchronizationValidation COMMAND particle_render_tests --gtest_filter=VulkanTest.*)
set_tests_properties(Particles.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;particles;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")

# Pre-baked light at run time (issue 21): ctest label `ibl`. The SH rotation, the 8x8 map, the
# probe index and blend on the CPU; extraction's IBL job; the geometry pass's IBL (golden).
add_executable(ibl_tests ibl_test.cpp ibl_render_test.cpp lightmap_render_test.cpp lightmap_truth_test.cpp)
target_link_libraries(ibl_tests PRIVATE halogen::testing halogen::gameplay halogen::bake GTest::gtest_main)
gtest_discover_tests(ibl_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(ibl_tests LABELS render ibl)
halogen_golden_tests(ibl_tests LABELS render ibl TESTS
  VulkanTest.ASphereLitByItsIblIsRedTowardsTheRedLightAndBlueTowardsTheBlueAndMatchesGolden
  VulkanTest.AFloorDrawsItsLightmapAndTheSunReachesOnlyTheTexelsThatSeeItAndMatchesGolden
  VulkanTest.ALightmappedCornellBoxIsWithinAFlipBoundOfTheGroundTruthsIndirectLight)
add_test(NAME Ibl.IsCleanUnderSynchronizationValidation COMMAND ibl_tests --gtest_filter=VulkanTest.*)
set_tests_properties(Ibl.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;ibl;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")

# Transparents and particles lit by the probes (issue 22 on issue 21's IBL): labels
# `transparent`, `particles` and `ibl`. Extraction's maps for glass and per-emitter IBL for
# particles on the CPU; the forward pass's IBL pipelines on the device (golden).
add_executable(transparent_ibl_tests transparent_ibl_test.cpp)
target_link_libraries(transparent_ibl_tests PRIVATE halogen::testing halogen::gameplay GTest::gtest_main)
gtest_discover_tests(transparent_ibl_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(transparent_ibl_tests LABELS render transparent particles ibl)
halogen_golden_tests(transparent_ibl_tests LABELS render transparent particles ibl TESTS
  VulkanTest.AGlassPaneUnderRedProbesIsRedderThanUnderBlueOnesAndMatchesGolden)
add_test(NAME TransparentIbl.IsCleanUnderSynchronizationValidation COMMAND transparent_ibl_tests --gtest_filter=VulkanTest.*)
set_tests_properties(TransparentIbl.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;transparent;particles;ibl;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")

# MSAA (issue 24, docs/plans/msaa.md): ctest label `msaa`. Step 1, the plumbing: the device's
# sample counts, pipelines at a count and shading per sample, a multisampled target resolved,
# with its own test shaders beside the renderer's; also under synchronization validation.
halogen_add_shaders(msaa_test_shaders OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/shaders/msaa_triangle.vert
                            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/msaa_coverage.frag)
add_executable(msaa_tests msaa_test.cpp msaa_deferred_test.cpp)
target_link_libraries(msaa_tests PRIVATE halogen::testing GTest::gtest_main)
add_dependencies(msaa_tests msaa_test_shaders)
gtest_discover_tests(msaa_tests PROPERTIES ENVIRONMENT "HALOGEN_VALIDATION=1"
                     ENVIRONMENT_MODIFICATION "HALOGEN_GOLDEN_LABEL=set:0")
halogen_discovered_labels(msaa_tests LABELS render msaa)
halogen_golden_tests(msaa_tests LABELS render msaa TESTS
  MsaaDeferred.CornellBoxAt4xMatchesGolden
  MsaaDeferred.FlightHelmetUnderTheSunAt4xMatchesGolden)
add_test(NAME Msaa.IsCleanUnderSynchronizationValidation COMMAND msaa_tests)
set_tests_properties(Msaa.IsCleanUnderSynchronizationValidation PROPERTIES
  ENVIRONMENT "HALOGEN_VALIDATION=sync" LABELS "render;msaa;sync" FAIL_REGULAR_EXPRESSION "SYNC-HAZARD")
