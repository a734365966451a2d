# The simulated world around the flight graph: Simbody plant, sensor models, renderer, mission
# worlds and scorers. It may use the flight layer (tasks) below it; nothing below uses it.
file(GLOB_RECURSE SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swiftlet_sim STATIC ${SIM_SOURCES})
target_include_directories(swiftlet_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(swiftlet_sim PUBLIC swiftlet_tasks swiftlet_core swiftlet_drivers ${OpenCV_LIBS}
                      PRIVATE SimTKsimbody SimTKmath SimTKcommon apriltag::apriltag swiftlet_warnings)
