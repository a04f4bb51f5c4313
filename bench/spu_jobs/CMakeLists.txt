# Google Benchmark for halogen::spu_jobs: empty-job cost, fiber park/resume, raw fcontext
# switch, and parallel_for speed-up for a sphere cull and a linear-blend skin. Usage and the
# latest figures: docs/spu_jobs.md.
find_package(Boost REQUIRED COMPONENTS context)
add_executable(spu_jobs_bench spu_jobs_bench.cpp)
target_link_libraries(spu_jobs_bench PRIVATE halogen::spu_jobs benchmark::benchmark Boost::context)
