# scripts/: the Lua 5.4 scripting layer. One sandboxed lua_State per script instance, run by
# one ECS system (ScriptHost) on one job. Depends on gameplay (components, events) and ecs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
find_package(Threads REQUIRED)  # the deadline watchdog

add_library(halogen_scripts
  src/lua_api.cpp
  src/lua_limits.cpp
  src/lua_hierarchy_api.cpp
  src/lua_particle_api.cpp
  src/lua_post_api.cpp
  src/lua_probe_api.cpp
  src/lua_state.cpp
  src/script_host.cpp
  src/watchdog.cpp)
add_library(halogen::scripts ALIAS halogen_scripts)
target_include_directories(halogen_scripts PUBLIC include)
# Lua stays private: no public header includes lua.h.
target_link_libraries(halogen_scripts PUBLIC halogen::ecs halogen::gameplay PRIVATE PkgConfig::LUA Threads::Threads)
