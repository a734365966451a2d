# The flight layer: tasks, the flight graph and its configuration, the mission kits. It sees
# core, pipelines and the driver interfaces only (tests/layers/check_layers.py).
file(GLOB TASK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/missions/*.cpp)
add_library(swiftlet_tasks STATIC ${TASK_SOURCES})
target_link_libraries(swiftlet_tasks PUBLIC swiftlet_core swiftlet_pipelines swiftlet_drivers
                      nlohmann_json::nlohmann_json PRIVATE swiftlet_warnings)

add_subdirectory(cli)
