# The `swiftlet` executable and its commands: the one place where the flight graph, the drivers
# and (with SWIFTLET_SIM) the simulator meet.
set(CLI_SOURCES cli.cpp detect_command.cpp events_command.cpp events_render_command.cpp latency_command.cpp morph_command.cpp spawn.cpp
                missions_command.cpp onboard_config.cpp replay_command.cpp report_command.cpp run_command.cpp run_outputs.cpp summary.cpp)
if(SWIFTLET_SIM)
  list(APPEND CLI_SOURCES sim_command.cpp hil_command.cpp)
endif()
add_library(swiftlet_cli STATIC ${CLI_SOURCES})
target_link_libraries(swiftlet_cli PUBLIC swiftlet_tasks swiftlet_drivers_events swiftlet_drivers_mavlink swiftlet_drivers_camera
                      swiftlet_drivers_rangefinder swiftlet_drivers_servo CLI11::CLI11 PRIVATE swiftlet_warnings)
if(SWIFTLET_SIM)
  target_link_libraries(swiftlet_cli PUBLIC swiftlet_sim)
  target_compile_definitions(swiftlet_cli PRIVATE SWIFTLET_WITH_SIM=1)
endif()
# --version: the project version and, in a git checkout, the commit it was configured at.
set(SWIFTLET_VERSION_TEXT "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _git_rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_rev)
    set(SWIFTLET_VERSION_TEXT "${PROJECT_VERSION} (${_git_rev})")
  endif()
endif()
target_compile_definitions(swiftlet_cli PRIVATE SWIFTLET_VERSION="${SWIFTLET_VERSION_TEXT}"
                           SWIFTLET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           SWIFTLET_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
add_executable(swiftlet main.cpp)
target_link_libraries(swiftlet PRIVATE swiftlet_malloc_hook swiftlet_cli swiftlet_warnings)
# build/<preset>/bin/swiftlet, whichever folder the sources sit in.
set_target_properties(swiftlet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
