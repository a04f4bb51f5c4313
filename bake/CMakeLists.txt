# bake/: the CPU ray tracer (Embree 3) on the fiber job system: ground-truth frames for
# error_bench, and the baker of static light. Reads render's CPU-side data (SceneAsset,
# FrameDescription, HostImage, the shared encoding header) and never touches Vulkan. Links
# halogen::render for that data until it lives in halogen::render_data (issue 18).
find_package(embree 3 REQUIRED)
find_package(glm REQUIRED)

add_library(halogen_bake
  src/ground_truth.cpp
  src/material.cpp
  src/progress.cpp
  src/tiles.cpp
  src/trace_scene.cpp
)
add_library(halogen::bake ALIAS halogen_bake)
target_include_directories(halogen_bake PUBLIC include)
target_link_libraries(halogen_bake PUBLIC halogen::render halogen::spu_jobs glm::glm PRIVATE embree)
