# halogen::spu_jobs: fiber job system (workers, fiber pool over Boost.Context fcontext,
# counters, parallel_for). Depends on nothing else of Halogen.
find_package(Boost REQUIRED COMPONENTS context)

add_library(halogen_spu_jobs
  src/fiber.cpp
  src/scheduler.cpp)
add_library(halogen::spu_jobs ALIAS halogen_spu_jobs)
target_include_directories(halogen_spu_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(halogen_spu_jobs PUBLIC Threads::Threads PRIVATE Boost::context)
target_compile_features(halogen_spu_jobs PUBLIC cxx_std_20)
