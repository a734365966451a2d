# The parsers' fuzz targets, one file each (fuzz_<name>.cpp: LLVMFuzzerTestOneInput on a byte
# span). With SWIFTLET_FUZZ (preset `fuzz`, clang) each is a libFuzzer binary, bin/fuzz_<name>,
# that `make fuzz` runs on its seed corpus corpus/<name>/. In every other build each is linked
# with fuzz_replay_main.cpp instead and ctest `fuzz_corpus_<name>` feeds it the committed corpus
# and the crashes fuzzing found (regressions/<name>/) once, so CI keeps them exercised without
# clang.
set(SWIFTLET_FUZZ_LIBS_mavlink swiftlet_drivers_mavlink)
set(SWIFTLET_FUZZ_LIBS_mcap swiftlet_core)
set(SWIFTLET_FUZZ_LIBS_events swiftlet_drivers_events)
set(SWIFTLET_FUZZ_LIBS_params swiftlet_tasks)
set(SWIFTLET_FUZZ_LIBS_teraranger swiftlet_drivers_rangefinder)
set(SWIFTLET_FUZZ_LIBS_arm_link swiftlet_drivers_servo)
set(SWIFTLET_FUZZ_LIBS_tag_image swiftlet_perception opencv_imgcodecs)
set(SWIFTLET_FUZZ_TARGETS mavlink mcap events params teraranger arm_link tag_image)

if(SWIFTLET_FUZZ)
  add_custom_target(fuzz_targets)
endif()
foreach(name IN LISTS SWIFTLET_FUZZ_TARGETS)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  if(SWIFTLET_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${SWIFTLET_FUZZ_LIBS_${name}} swiftlet_warnings)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    add_dependencies(fuzz_targets fuzz_${name})
  else()
    add_executable(fuzz_replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${SWIFTLET_FUZZ_LIBS_${name}} swiftlet_warnings)
    add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
             ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endforeach()
