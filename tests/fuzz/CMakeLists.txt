# tests/fuzz: libFuzzer harnesses (configure with clang and -DHALOGEN_FUZZ=ON, as tools/sanitize.sh
# does): the glTF loader, scene and level files, replay files and the Lua API. Each is seeded
# from the project's assets and tests; under ctest (label `fuzz`) each runs 60 s, then replays
# its regression inputs (tests/fuzz/regressions/<name>/: what fuzzing found, now fixed). The
# harness's own stderr is closed (-close_fd_mask=2: every refused input logs a line); libFuzzer
# keeps its own, so crashes and sanitizer reports still show.
set(fuzz_seconds 60 CACHE STRING "Seconds each fuzzer runs under ctest")
set(assets ${PROJECT_SOURCE_DIR}/assets)

add_executable(gltf_fuzz gltf_fuzz.cpp)
target_link_libraries(gltf_fuzz PRIVATE halogen::render_data)
add_executable(scene_fuzz scene_fuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE halogen_sandbox_lib)
target_compile_definitions(scene_fuzz PRIVATE HALOGEN_ASSET_DIR="${assets}")
add_executable(replay_fuzz replay_fuzz.cpp)
target_link_libraries(replay_fuzz PRIVATE halogen_sandbox_lib)
add_executable(lua_fuzz lua_fuzz.cpp)
target_link_libraries(lua_fuzz PRIVATE halogen::scripts halogen::gameplay)

# Seed corpora, copied into the build tree (libFuzzer adds what it finds to the first folder).
set(seeds_gltf ${assets}/gltf/SimpleSkin/SimpleSkin.gltf ${assets}/gltf/CornellBox/CornellBox.glb
    ${assets}/gltf/FlightHelmet/FlightHelmet.gltf)
file(GLOB seeds_scene ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scene/*.json)
list(APPEND seeds_scene ${assets}/scenes/sun_courtyard.json)
file(GLOB seeds_replay ${PROJECT_SOURCE_DIR}/tests/replays/*.hreplay ${assets}/replays/*.hreplay)
file(GLOB seeds_lua ${PROJECT_SOURCE_DIR}/scripts/lua/*.lua)
set(max_len_gltf 65536)
set(max_len_scene 20000)
set(max_len_replay 65536)
set(max_len_lua 8192)
foreach(name gltf scene replay lua)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_BINARY_DIR}/fuzz-corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  file(COPY ${seeds_${name}} DESTINATION ${corpus})
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  add_test(NAME Fuzz.${name}
           COMMAND ${name}_fuzz -max_total_time=${fuzz_seconds} -max_len=${max_len_${name}} -timeout=10
                   -rss_limit_mb=2048 -close_fd_mask=2 -print_final_stats=1 ${dict} ${corpus})
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  file(GLOB regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(regressions)
    add_test(NAME Fuzz.${name}_regressions COMMAND ${name}_fuzz ${regressions})
    set_tests_properties(Fuzz.${name}_regressions PROPERTIES LABELS "fuzz;hostile" TIMEOUT 300)
  endif()
endforeach()
