find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# Real recorded data the tests read is committed under tests/data (provenance and licences in
# tests/data/README.md); nothing reads outside the repository.
set(SWIFTLET_DATA_DIR "${PROJECT_SOURCE_DIR}/tests/data")

# One test executable per folder, so a folder builds and runs alone.
function(swiftlet_test name dir)
  file(GLOB SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT SRC)
    return()
  endif()
  add_executable(test_${name} ${SRC})
  target_link_libraries(test_${name} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main swiftlet_warnings)
  target_compile_definitions(test_${name} PRIVATE
    SWIFTLET_DATA_DIR="${SWIFTLET_DATA_DIR}"
    SWIFTLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWIFTLET_BINARY="$<TARGET_FILE:swiftlet>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

swiftlet_test(core unit/core swiftlet_core)
swiftlet_test(control unit/control swiftlet_control)
swiftlet_test(estimation unit/estimation swiftlet_estimation)
swiftlet_test(planning unit/planning swiftlet_planning swiftlet_mission)
swiftlet_test(sim unit/sim swiftlet_sim swiftlet_control)
swiftlet_test(tasks unit/tasks swiftlet_tasks)
swiftlet_test(perception unit/perception swiftlet_perception swiftlet_sim)
swiftlet_test(integration integration swiftlet_tasks swiftlet_core nlohmann_json::nlohmann_json)
if(TARGET test_integration)
  add_dependencies(test_integration swiftlet)
endif()

# Reference solutions from a general NLP solver (Ipopt), for tests only: no production target
# links it. Required, as tools/install-deps.sh installs it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
swiftlet_test(reference reference swiftlet_control PkgConfig::IPOPT)

file(GLOB BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(BENCH_SRC)
add_executable(swiftlet_bench ${BENCH_SRC})
target_link_libraries(swiftlet_bench PRIVATE swiftlet_tasks benchmark::benchmark_main swiftlet_warnings)
# The gap benchmark reads the gap camera from config/vehicles/gap_830g.yaml.
target_compile_definitions(swiftlet_bench PRIVATE SWIFTLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The report plotter's own checks (Python + matplotlib, synthetic input).
add_test(NAME plot_report COMMAND bash ${PROJECT_SOURCE_DIR}/tools/report/test_plot_report.sh)
set_tests_properties(plot_report PROPERTIES TIMEOUT 300)

# Issue 07: the repository stands alone — no tracked file names a path outside it.
add_test(NAME self_contained COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(self_contained PROPERTIES TIMEOUT 60)
