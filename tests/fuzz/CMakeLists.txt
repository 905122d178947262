# The fuzz targets of the decoders.  In every build, a GoogleTest replays the
# kept inputs (corpus/<target>/: seeds and crash regressions) and seeded
# mutations of them.  With clang and -DWTIM_FUZZ=ON, in a build tree of its
# own, each target is also a libFuzzer executable:
#   CXX=clang++ cmake -S . -B build-fuzz -DWTIM_FUZZ=ON && cmake --build build-fuzz --target drivers_fuzzers
#   build-fuzz/bin/fuzz_candump_line -max_total_time=60 tests/drivers/fuzz/corpus/candump_line
add_library(wtim_drivers_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(wtim_drivers_fuzz_targets PUBLIC wtim::drivers PRIVATE wtim_warnings)

wtim_add_gtest(NAME drivers_fuzz_replay_test
  SOURCES fuzz_replay_test.cpp
  LIBS wtim_drivers_fuzz_targets
  LABELS unit)
target_compile_definitions(drivers_fuzz_replay_test PRIVATE WTIM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")

if(WTIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WTIM_FUZZ needs clang (libFuzzer): CXX=clang++")
  endif()
  add_custom_target(drivers_fuzzers)
  foreach(target odrive cia402 candump_line raw_frame)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE WTIM_FUZZ_TARGET=${target})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${target} PRIVATE wtim_drivers_fuzz_targets wtim_warnings)
    add_dependencies(drivers_fuzzers fuzz_${target})
  endforeach()
endif()
