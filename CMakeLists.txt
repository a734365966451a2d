# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(swiftlet VERSION 0.7.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWIFTLET_WERROR "Treat warnings as errors" OFF)
option(SWIFTLET_BUILD_TESTS "Build tests and benchmarks" ON)
# OFF: the onboard build — the flight graph and the run/replay/detect/report commands without
# Simbody or the renderer.
option(SWIFTLET_SIM "Build the simulator (Simbody plant, renderer, `swiftlet sim`)" ON)
# The parsers' libFuzzer targets (tests/fuzz, `make fuzz`, preset `fuzz`): clang only. Every
# library is then built with the fuzzer's coverage instrumentation and ASan+UBSan, so what a
# target reaches in our code guides the fuzzer and any memory error or UB aborts the run.
option(SWIFTLET_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan+UBSan)" OFF)
if(SWIFTLET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWIFTLET_FUZZ needs clang's libFuzzer (cmake --preset fuzz); the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The malloc hook (core/malloc_hook.cpp) counts heap allocations per thread and serves the
# detectors' per-frame arenas. Sanitizers and libFuzzer replace malloc themselves, so builds with
# them go without it (and report no allocation counts).
if(SWIFTLET_FUZZ OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_malloc_hook_default OFF)
else()
  set(_malloc_hook_default ON)
endif()
option(SWIFTLET_MALLOC_HOOK "Link the counting malloc hook into the executables" ${_malloc_hook_default})

add_library(swiftlet_warnings INTERFACE)
target_compile_options(swiftlet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
                       $<$<BOOL:${SWIFTLET_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
if(SWIFTLET_SIM)
  find_package(Simbody REQUIRED)
endif()
find_package(Threads REQUIRED)
# Cameras: OpenCV for image I/O, PnP and the gap detector's edge/contour steps; the AprilTag
# library (Debian libapriltag) for tag detection and the pad's tag texture.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(apriltag REQUIRED)

# Folders are libraries; the layers (tests/layers/check_layers.py) are what each links:
# pipelines -> core/msg; drivers -> core; tasks (flight) -> pipelines, core, drivers;
# sim -> tasks and below; tasks/cli (the swiftlet executable) -> everything.
add_subdirectory(core)
add_subdirectory(pipelines)
add_subdirectory(drivers)
add_subdirectory(tasks)
if(SWIFTLET_SIM)
  add_subdirectory(sim)
endif()

if(SWIFTLET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(SWIFTLET_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
