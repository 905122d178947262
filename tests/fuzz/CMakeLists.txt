# The fuzz targets of every parser of outside input (fuzz_targets.hpp).  In
# every build, a GoogleTest replays the kept inputs (corpus/<target>/: seeds
# and crash regressions) and seeded mutations of them.  With clang and
# -DWTIM_FUZZ=ON, in a build tree of its own (./dev.sh fuzz), each target is
# also a libFuzzer executable fuzz_<target>, run by run_fuzzers.sh:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DWTIM_FUZZ=ON && cmake --build build-fuzz --target wtim_fuzzers
#   build-fuzz/bin/fuzz_candump_line -max_total_time=60 tests/fuzz/corpus/candump_line
set(WTIM_FUZZ_TARGETS odrive cia402 candump_line raw_frame model_config measurement_csv lcm_log)
# Whole solves (Ceres): built by `wtim_fuzzers_solves`, run by hand for the
# campaign (README); the normal build's replay test runs their corpus and
# mutations in CI.  Kept out of `wtim_fuzzers` so that ./dev.sh fuzz does not
# compile the estimator and the lab under clang in CI's time.
set(WTIM_FUZZ_SOLVE_TARGETS whole_fit soil_tests)

add_library(wtim_fuzz_targets STATIC promise.cpp drivers_targets.cpp config_targets.cpp csv_targets.cpp lcm_log_target.cpp)
target_link_libraries(wtim_fuzz_targets PUBLIC wtim::drivers wtim::config wtim::io PRIVATE wtim_warnings)
add_library(wtim_fuzz_solve_targets STATIC fit_targets.cpp)
target_link_libraries(wtim_fuzz_solve_targets PUBLIC wtim_fuzz_targets wtim::estimator wtim::lab PRIVATE wtim_warnings)
target_compile_definitions(wtim_fuzz_solve_targets PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

wtim_add_gtest(NAME fuzz_replay_test
  SOURCES fuzz_replay_test.cpp
  LIBS wtim_fuzz_solve_targets
  LABELS unit)
target_compile_definitions(fuzz_replay_test PRIVATE WTIM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus"
                                                   WTIM_FUZZ_SOLVE_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus_solves")

if(WTIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WTIM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_custom_target(wtim_fuzzers)
  foreach(target ${WTIM_FUZZ_TARGETS})
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE WTIM_FUZZ_TARGET=${target})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE wtim_fuzz_targets wtim_warnings)
    add_dependencies(wtim_fuzzers fuzz_${target})
  endforeach()
  add_custom_target(wtim_fuzzers_solves)
  foreach(target ${WTIM_FUZZ_SOLVE_TARGETS})
    add_executable(fuzz_${target} EXCLUDE_FROM_ALL fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE WTIM_FUZZ_TARGET=${target})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE wtim_fuzz_solve_targets wtim_warnings)
    add_dependencies(wtim_fuzzers_solves fuzz_${target})
  endforeach()
endif()
