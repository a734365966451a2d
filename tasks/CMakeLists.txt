file(GLOB TASK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TASK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(swiftlet_tasks STATIC ${TASK_SOURCES} ${PROJECT_SOURCE_DIR}/core/msg/header.hpp)
set_target_properties(swiftlet_tasks PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(swiftlet_tasks PUBLIC swiftlet_core swiftlet_pipelines swiftlet_drivers swiftlet_sim
                      nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE swiftlet_warnings)
target_compile_definitions(swiftlet_tasks PRIVATE SWIFTLET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                           SWIFTLET_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
add_executable(swiftlet main.cpp)
target_link_libraries(swiftlet PRIVATE swiftlet_tasks swiftlet_warnings)
