# halogen_ecs: entities, sparse-set component storage, views, deferred commands and the
# system scheduler. Depends on nothing else of Halogen; gameplay/ supplies the executor.
add_library(halogen_ecs STATIC
  src/check.cpp
  src/entity_allocator.cpp
  src/sparse_set.cpp
  src/group_state.cpp
  src/registry.cpp
  src/byte_arena.cpp
  src/command_buffer.cpp
  src/access.cpp
  src/frame_graph.cpp
  src/serial_executor.cpp
  src/scheduler.cpp
)
add_library(halogen::ecs ALIAS halogen_ecs)
target_include_directories(halogen_ecs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(halogen_ecs PUBLIC cxx_std_20)
target_link_libraries(halogen_ecs PUBLIC Threads::Threads)
