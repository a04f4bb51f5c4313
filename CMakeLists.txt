# Halogen: a Killzone 2-style deferred renderer on Vulkan, fed by an ECS on a fiber job system.
# One library target per top-level folder; dependencies point one way (docs/ARCHITECTURE.md).
cmake_minimum_required(VERSION 3.25)
project(Halogen VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HALOGEN_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(HALOGEN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HALOGEN_BUILD_BENCH "Build the Google Benchmark targets" ON)
set(HALOGEN_SANITIZE "" CACHE STRING "Sanitizer build: address, thread, undefined or a comma list (empty: none)")
option(HALOGEN_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# Vulkan structs are written `VkFooInfo info{VK_STRUCTURE_TYPE_FOO_INFO};`: the remaining members
# are value-initialised (zero), which is exactly what is wanted, so this -Wextra warning is noise.
add_compile_options(-Wno-missing-field-initializers)
if(HALOGEN_WERROR)
  add_compile_options(-Werror)
endif()
if(HALOGEN_SANITIZE)
  add_compile_options(-fsanitize=${HALOGEN_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${HALOGEN_SANITIZE})
  if(HALOGEN_SANITIZE MATCHES "undefined")
    # A UBSan report fails the test instead of scrolling by.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  # Lets spu_jobs annotate fiber switches for the sanitizers in use.
  string(REPLACE "," ";" halogen_sanitizers "${HALOGEN_SANITIZE}")
  foreach(s IN LISTS halogen_sanitizers)
    string(TOUPPER "${s}" s)
    add_compile_definitions(HALOGEN_SANITIZE_${s}=1)
  endforeach()
endif()
if(HALOGEN_FUZZ)
  # Coverage for libFuzzer in every library; the harnesses link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HalogenShaders)

find_package(Threads REQUIRED)

# Libraries, in dependency order. A folder joins the build once it holds its CMakeLists.txt.
foreach(lib spu_jobs ecs render bake gameplay scripts sandbox)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()
# The game side never sees Vulkan: gameplay and scripts link the renderer's CPU side
# (halogen::render_data), not its backend.
include(HalogenLinkCheck)
foreach(lib halogen_gameplay halogen_scripts halogen_bake_lib)
  halogen_forbid_links(${lib} FORBIDDEN halogen_render Vulkan::Vulkan glfw)
endforeach()
# Asset generators (tools/make_decal_textures.cpp); built with the libraries, run by hand.
add_subdirectory(tools)

if(HALOGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HALOGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
