find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The host's python3: CMake 3.25 gives imported executables the cross build's emulator too, and
# ctest would start it under qemu-aarch64.
set_property(TARGET Python3::Interpreter PROPERTY CROSSCOMPILING_EMULATOR "")
find_package(benchmark REQUIRED)
include(GoogleTest)

# Real recorded data the tests read is committed under tests/data (provenance and licences in
# tests/data/README.md); nothing reads outside the repository.
set(SWIFTLET_DATA_DIR "${PROJECT_SOURCE_DIR}/tests/data")

# A cross build (cmake/toolchains/) runs each test executable through CMAKE_CROSSCOMPILING_EMULATOR
# (qemu-aarch64); the tests that start `swiftlet` through a shell (run_swiftlet.hpp) start it
# through the emulator too, so nothing needs binfmt_misc. An execl() of SWIFTLET_BINARY
# (integration/, sim builds only) would not take the prefix.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " SWIFTLET_EMULATOR_CMD)
  set(SWIFTLET_BINARY_CMD "${SWIFTLET_EMULATOR_CMD} $<TARGET_FILE:swiftlet>")
else()
  set(SWIFTLET_BINARY_CMD "$<TARGET_FILE:swiftlet>")
endif()

# One test executable per folder, so a folder builds and runs alone. Its tests are labelled with
# the top folder (unit, flight_cli, reference, ...), for `ctest -L`.
function(swiftlet_test name dir)
  file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT SRC)
    return()
  endif()
  add_executable(test_${name} ${SRC})
  # Every test binary runs on the counting malloc (core/heap.hpp), as the flight binary does.
  target_link_libraries(test_${name} PRIVATE ${ARGN} swiftlet_malloc_hook GTest::gmock GTest::gtest_main swiftlet_warnings)
  target_compile_definitions(test_${name} PRIVATE
    SWIFTLET_MALLOC_HOOK=$<BOOL:${SWIFTLET_MALLOC_HOOK}>
    SWIFTLET_DATA_DIR="${SWIFTLET_DATA_DIR}"
    SWIFTLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWIFTLET_BINARY="${SWIFTLET_BINARY_CMD}")
  string(REGEX REPLACE "/.*" "" top "${dir}")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${top})
endfunction()

swiftlet_test(core unit/core swiftlet_core)
swiftlet_test(control unit/control swiftlet_control)
swiftlet_test(estimation unit/estimation swiftlet_estimation)
swiftlet_test(planning unit/planning swiftlet_planning swiftlet_mission)
# The perception-latency model of App. C and Table C.1, on its closed forms.
swiftlet_test(analysis unit/analysis swiftlet_analysis)
swiftlet_test(mission unit/mission swiftlet_mission)
swiftlet_test(tasks unit/tasks swiftlet_tasks)
swiftlet_test(drivers unit/drivers swiftlet_drivers_events)
# MAVLink 2: the codec, signing, and interop with node-mavlink (tools/mavlink-peer).
swiftlet_test(mavlink unit/mavlink swiftlet_drivers_mavlink nlohmann_json::nlohmann_json)
# The hardware drivers without their hardware: the TeraRanger Evo and the arm link over pseudo-
# terminals, the OpenCV camera on video files written by the test.
swiftlet_test(hw_drivers unit/hw_drivers swiftlet_core swiftlet_drivers_rangefinder swiftlet_drivers_servo swiftlet_drivers_camera
              opencv_core opencv_videoio)
# The event-based obstacle detector (D.3.1) and the obstacle tracker, on synthetic event streams.
swiftlet_test(event unit/event swiftlet_perception swiftlet_estimation)
# The flight build's own commands (replay, detect, report, bad input): no simulator needed.
swiftlet_test(flight_cli flight_cli swiftlet_core nlohmann_json::nlohmann_json)
add_dependencies(test_flight_cli swiftlet)
# tests/replay's fixtures were recorded on x86-64 and replay there bit for bit; elsewhere (aarch64:
# fused multiply-adds, its libm and OpenCV) outputs differ in the last bits: 3.6e-13 at most
# measured, against a tolerance of 1e-9 (replay_fixture_test.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(test_flight_cli PRIVATE SWIFTLET_REPLAY_FIXTURE_TOLERANCE=0.0)
else()
  target_compile_definitions(test_flight_cli PRIVATE SWIFTLET_REPLAY_FIXTURE_TOLERANCE=1e-9)
endif()
if(SWIFTLET_SIM)
  swiftlet_test(sim unit/sim swiftlet_sim swiftlet_control)
  swiftlet_test(perception unit/perception swiftlet_perception swiftlet_sim)
  swiftlet_test(integration integration swiftlet_sim swiftlet_core nlohmann_json::nlohmann_json)
  add_dependencies(test_integration swiftlet)
  # Hardware in the loop: swiftlet run ⇄ MAVLink 2 ⇄ node-mavlink's fake PX4 ⇄ swiftlet hil (the
  # plant), all in real time, so one at a time (RUN_SERIAL): ~25 s of wall time each.
  add_executable(test_hil hil/hil_test.cpp)
  target_link_libraries(test_hil PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main util swiftlet_warnings)
  target_compile_definitions(test_hil PRIVATE SWIFTLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWIFTLET_BINARY="$<TARGET_FILE:swiftlet>")
  add_dependencies(test_hil swiftlet)
  gtest_discover_tests(test_hil DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # The README's metric glossary is the scorers' own tables (swiftlet metrics --markdown).
  add_test(NAME readme_glossary COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/readme-glossary.py
           $<TARGET_FILE:swiftlet> ${PROJECT_SOURCE_DIR}/README.md --check)
endif()

# The parsers' fuzz targets: here each replays its committed corpus and regressions once, as
# ctest fuzz_corpus_<name>, without libFuzzer (tests/fuzz; `make fuzz` fuzzes them with clang).
add_subdirectory(fuzz)

# The layers (tasks/ never includes sim/, ...), read off every #include line.
add_test(NAME layers COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR})

# Reference solutions from a general NLP solver (Ipopt), for tests only: no production target
# links it. Required, as tools/install-deps.sh installs it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
swiftlet_test(reference reference swiftlet_control PkgConfig::IPOPT)

file(GLOB BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(BENCH_SRC AND SWIFTLET_SIM)
add_executable(swiftlet_bench ${BENCH_SRC})
target_link_libraries(swiftlet_bench PRIVATE swiftlet_malloc_hook swiftlet_sim swiftlet_drivers_events benchmark::benchmark_main swiftlet_warnings)
# The gap benchmark reads the gap camera from config/vehicles/gap_830g.yaml; the event decoder
# benchmark a recording in tests/data.
target_compile_definitions(swiftlet_bench PRIVATE SWIFTLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SWIFTLET_DATA_DIR="${SWIFTLET_DATA_DIR}")
endif()

# The report plotter's own checks (Python + matplotlib, synthetic input).
add_test(NAME plot_report COMMAND bash ${PROJECT_SOURCE_DIR}/tools/report/test_plot_report.sh)
# ~70 s of CPU (some 20 plotter runs); the margin is for a loaded machine.
set_tests_properties(plot_report PROPERTIES TIMEOUT 900)
add_test(NAME layers_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test)

# The flight build links nothing of Simbody (the onboard binary). Cross-built, the target's own
# loader lists the libraries under the emulator (LD_TRACE_LOADED_OBJECTS is what ldd sets).
if(NOT SWIFTLET_SIM)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    set(_ldd "${SWIFTLET_EMULATOR_CMD} -E LD_TRACE_LOADED_OBJECTS=1")
  else()
    set(_ldd ldd)
  endif()
  add_test(NAME flight_build_links_no_simbody
           COMMAND bash -c "${_ldd} '$<TARGET_FILE:swiftlet>' > /dev/null && ! ${_ldd} '$<TARGET_FILE:swiftlet>' | grep -i simtk")
endif()

# The repository stands alone — no tracked file names a path outside it.
add_test(NAME self_contained COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(self_contained PROPERTIES TIMEOUT 60)
