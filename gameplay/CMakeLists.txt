# gameplay/: components and systems of the game world (transforms, paths, skeletal animation
# and skinning), the ECS-on-jobs glue (JobExecutor), the extraction jobs that turn ECS render
# components into FrameDescriptions, and the deterministic collision world and first-person
# player (docs/gameplay.md).
add_library(halogen_gameplay
  src/animation.cpp
  src/animation_system.cpp
  src/collision.cpp
  src/components.cpp
  src/decals.cpp
  src/extraction.cpp
  src/extraction_particles.cpp
  src/extraction_ibl.cpp
  src/job_executor.cpp
  src/particles.cpp
  src/particle_presets.cpp
  src/path_follower.cpp
  src/player.cpp
  src/skinning.cpp
  src/transform_system.cpp)
add_library(halogen::gameplay ALIAS halogen_gameplay)
target_include_directories(halogen_gameplay PUBLIC include)
target_link_libraries(halogen_gameplay PUBLIC halogen::ecs halogen::spu_jobs halogen::render_data)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(halogen_gameplay PRIVATE PkgConfig::XXHASH)  # the shadow lists' cache keys
# Replays must reproduce every bit of collision and player movement on any machine: no fused
# multiply-add contraction (it differs between targets that have FMA and those that do not).
set_source_files_properties(src/collision.cpp src/player.cpp src/particles.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
