file(GLOB_RECURSE SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swiftlet_sim STATIC ${SIM_SOURCES} ${PROJECT_SOURCE_DIR}/core/msg/header.hpp)
set_target_properties(swiftlet_sim PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(swiftlet_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(swiftlet_sim PUBLIC swiftlet_core swiftlet_drivers ${OpenCV_LIBS}
                      PRIVATE SimTKsimbody SimTKmath SimTKcommon apriltag::apriltag swiftlet_warnings)
