# core_msg: the plain message structs and the Params protocol; header-only, Eigen only.
add_library(swiftlet_core_msg INTERFACE)
target_include_directories(swiftlet_core_msg INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(swiftlet_core_msg INTERFACE Eigen3::Eigen)

find_package(ZLIB REQUIRED)
# MCAP chunk compression (core/mcap): zstd (the default) and lz4 (frame format).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# core and its sub-folders (mcap/, trace/); core/msg is header-only.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/malloc_hook.cpp)
add_library(swiftlet_core STATIC ${CORE_SOURCES})
target_link_libraries(swiftlet_core PUBLIC swiftlet_core_msg Boost::boost yaml-cpp spdlog::spdlog
                      nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4 swiftlet_warnings)

# The malloc hook (core/heap.hpp): an object library, because the definitions of malloc & co.
# must be linked into each executable itself. `swiftlet_malloc_hook` is empty when the option is
# off, so executables link it unconditionally.
add_library(swiftlet_malloc_hook INTERFACE)
if(SWIFTLET_MALLOC_HOOK)
  add_library(swiftlet_malloc_hook_objects OBJECT malloc_hook.cpp)
  target_link_libraries(swiftlet_malloc_hook_objects PRIVATE swiftlet_core swiftlet_warnings)
  target_link_libraries(swiftlet_malloc_hook INTERFACE swiftlet_malloc_hook_objects $<TARGET_OBJECTS:swiftlet_malloc_hook_objects>)
endif()
