# GLSL -> SPIR-V at build time with glslangValidator. A shader error fails the build and
# glslangValidator prints "ERROR: <file>:<line>: ...". Included GLSL headers are tracked as
# dependencies so editing one rebuilds the shaders that use it.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# halogen_add_shaders(<target> OUTPUT_DIR <dir> INCLUDE_DIRS <dirs...> SOURCES <files...>)
function(halogen_add_shaders target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIR" "SOURCES;INCLUDE_DIRS" ${ARGN})
  set(outputs)
  set(include_flags)
  set(include_deps)
  foreach(dir ${ARG_INCLUDE_DIRS})
    list(APPEND include_flags -I${dir})
    file(GLOB headers CONFIGURE_DEPENDS ${dir}/*.glsl ${dir}/*.h)
    list(APPEND include_deps ${headers})
  endforeach()
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME)
    set(out ${ARG_OUTPUT_DIR}/${name}.spv)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${ARG_OUTPUT_DIR}
      COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.2 ${include_flags} -o ${out} ${src}
      DEPENDS ${src} ${include_deps}
      COMMENT "glslang ${name}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outputs})
endfunction()
