# gameplay/: components and systems of the game world (transforms, skeletal animation and
# skinning), the ECS-on-jobs glue (JobExecutor), and the extraction jobs that turn ECS render
# components into FrameDescriptions.
add_library(halogen_gameplay
  src/animation.cpp
  src/animation_system.cpp
  src/components.cpp
  src/extraction.cpp
  src/job_executor.cpp
  src/path_follower.cpp
  src/skinning.cpp
  src/transform_system.cpp)
add_library(halogen::gameplay ALIAS halogen_gameplay)
target_include_directories(halogen_gameplay PUBLIC include)
target_link_libraries(halogen_gameplay PUBLIC halogen::ecs halogen::spu_jobs halogen::render)
