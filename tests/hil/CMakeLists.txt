# The HIL tests (issue 5), ctest label `hil` and no other, so that
# `ctest -L hil` runs exactly them.  Each test is one command run on a real
# vcan0 by hil/run_on_vcan.sh: natively where the machine has vcan0, else in
# a QEMU guest booted for it (hil/vcan_guest.sh), else skipped, or failed
# under WTIM_REQUIRE_VCAN=1.  Artefacts: <build>/hil/<test>/ (console.log,
# gtest.xml, artefacts/).
set(WTIM_HIL_RUN "${PROJECT_SOURCE_DIR}/hil/run_on_vcan.sh")
set(WTIM_HIL_OUT "${PROJECT_BINARY_DIR}/hil")

add_library(wtim_hil_test_support STATIC support/hil_env.cpp support/child_process.cpp)
target_include_directories(wtim_hil_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wtim_hil_test_support PRIVATE wtim_warnings)

# Fetches the kernel and builds the initramfs once, before any guest boots,
# and measures the guest's headroom (hil/measure_slowdown.sh, one round) into
# <build>/hil/slowdown/slowdown.json for the scenarios' rig check.
add_test(NAME hil.prepare_guest COMMAND "${WTIM_HIL_RUN}" --prepare --measure-slowdown "${PROJECT_BINARY_DIR}")
set_tests_properties(hil.prepare_guest PROPERTIES LABELS hil FIXTURES_SETUP wtim_hil_guest
                                                  SKIP_RETURN_CODE 77 TIMEOUT 900)

# wtim_add_hil_test(NAME name COMMAND exe args... [TIMEOUT s]): one guest boot.
# A GoogleTest command writes its XML into the run's folder, and a run that
# selected no test at all fails.
function(wtim_add_hil_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "COMMAND" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 900)
  endif()
  set(out "${WTIM_HIL_OUT}/${ARG_NAME}")
  add_test(NAME hil.${ARG_NAME}
           COMMAND "${WTIM_HIL_RUN}" --out "${out}" -- ${ARG_COMMAND} "--gtest_output=xml:${out}/artefacts/gtest.xml")
  # One guest at a time: each takes a whole core under software emulation.
  set_tests_properties(hil.${ARG_NAME} PROPERTIES LABELS hil FIXTURES_REQUIRED wtim_hil_guest
                       SKIP_RETURN_CODE 77 TIMEOUT ${ARG_TIMEOUT} RESOURCE_LOCK wtim_hil_guest
                       FAIL_REGULAR_EXPRESSION "Running 0 tests from")
endfunction()

add_test(NAME hil.harness_selftest
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/harness_selftest.sh" "${WTIM_HIL_RUN}" "${WTIM_HIL_OUT}/harness_selftest")
set_tests_properties(hil.harness_selftest PROPERTIES LABELS hil FIXTURES_REQUIRED wtim_hil_guest
                     SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK wtim_hil_guest)

# The drivers' own vcan tests, which skip on this CAN-less kernel.
wtim_add_hil_test(NAME drivers_can_socket
  COMMAND $<TARGET_FILE:drivers_test> --gtest_filter=CanSocket.Vcan*)

add_executable(hil_can_utils_test can_utils_test.cpp)
target_link_libraries(hil_can_utils_test PRIVATE wtim_hil_test_support wtim::drivers GTest::gtest GTest::gtest_main wtim_warnings)
wtim_add_hil_test(NAME can_utils COMMAND $<TARGET_FILE:hil_can_utils_test>)

find_package(nlohmann_json 3 REQUIRED)

# The scenarios (issue 5): wtim-node against wtim-plant on vcan0, recorded by
# the real lcm-logger and candump.
# Scenario 5's malloc probe, LD_PRELOADed into the node of every scenario.
add_library(wtim_thread_alloc_probe MODULE support/thread_alloc_probe.cpp)
target_link_libraries(wtim_thread_alloc_probe PRIVATE ${CMAKE_DL_LIBS} wtim_warnings)

add_library(wtim_hil_scenario_support STATIC support/scenario.cpp support/scenario_log.cpp support/scenario_report.cpp
            support/scenario_checks.cpp support/rig_headroom.cpp)
target_include_directories(wtim_hil_scenario_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wtim_hil_scenario_support PUBLIC wtim_hil_test_support wtim::firmware wtim::drivers wtim::lcmtypes
                      nlohmann_json::nlohmann_json GTest::gtest PRIVATE wtim_warnings)
target_compile_definitions(wtim_hil_scenario_support PRIVATE WTIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
                           WTIM_ALLOC_PROBE_PATH="$<TARGET_FILE:wtim_thread_alloc_probe>")
add_dependencies(wtim_hil_scenario_support wtim_thread_alloc_probe)

# The probe itself, on the host: it counts the named thread's allocations and
# nobody else's (a probe that always said 0 would pass scenario 5).
find_package(Threads REQUIRED)
add_executable(hil_alloc_probe_target support/alloc_probe_target.cpp)
target_link_libraries(hil_alloc_probe_target PRIVATE Threads::Threads wtim_warnings)
add_executable(hil_alloc_probe_test alloc_probe_test.cpp)
target_link_libraries(hil_alloc_probe_test PRIVATE wtim_hil_test_support nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main wtim_warnings)
target_compile_definitions(hil_alloc_probe_test PRIVATE WTIM_ALLOC_PROBE_PATH="$<TARGET_FILE:wtim_thread_alloc_probe>"
                           WTIM_ALLOC_PROBE_TARGET="$<TARGET_FILE:hil_alloc_probe_target>")
add_dependencies(hil_alloc_probe_test wtim_thread_alloc_probe hil_alloc_probe_target)
add_test(NAME hil.alloc_probe COMMAND hil_alloc_probe_test)
set_tests_properties(hil.alloc_probe PROPERTIES LABELS hil)

# wtim_add_hil_scenario(NAME name SOURCES ... [TIMEOUT s]): a scenario test
# binary run by one guest boot (its HilScenario.* tests); it needs the node
# and the plant built.
function(wtim_add_hil_scenario)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES" ${ARGN})
  add_executable(hil_${ARG_NAME}_test ${ARG_SOURCES})
  target_link_libraries(hil_${ARG_NAME}_test PRIVATE wtim_hil_scenario_support wtim::plant GTest::gtest GTest::gtest_main
                        wtim_warnings)
  target_compile_definitions(hil_${ARG_NAME}_test PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             WTIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(hil_${ARG_NAME}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  add_dependencies(hil_${ARG_NAME}_test wtim-node wtim-plant)
  wtim_add_hil_test(NAME scenario_${ARG_NAME} COMMAND $<TARGET_FILE:hil_${ARG_NAME}_test> --gtest_filter=HilScenario.*
                    TIMEOUT ${ARG_TIMEOUT})
  # Two emulated CPUs, so that the node and the plant do not take turns on
  # one, and nothing else at the same time: both host cores are the guest's.
  # A rig that fell behind (support/rig_headroom.hpp) skips outside CI: gtest
  # prints SKIPPED for it, and ctest shows the test as skipped, not passed.
  set_tests_properties(hil.scenario_${ARG_NAME} PROPERTIES ENVIRONMENT WTIM_HIL_SMP=2 RUN_SERIAL TRUE
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\] HilScenario\\.")
endfunction()

if(TARGET wtim-node AND TARGET wtim-plant AND TARGET wtim::lcmtypes)
  wtim_add_hil_scenario(NAME convergence SOURCES scenario_convergence_test.cpp TIMEOUT 900)
  wtim_add_hil_scenario(NAME transition SOURCES scenario_transition_test.cpp TIMEOUT 900)
  wtim_add_hil_scenario(NAME faults SOURCES scenario_faults_test.cpp TIMEOUT 900)
  wtim_add_hil_scenario(NAME latency SOURCES scenario_latency_test.cpp TIMEOUT 900)
  wtim_add_hil_scenario(NAME fast_path SOURCES scenario_fast_path_test.cpp TIMEOUT 900)
  # Scenario 4's other half, on the host (no vcan0): the same config over
  # wtim-node --sim's in-process transport.  Alone on the machine, as the
  # guests are, so that its figure is not another test's load.
  add_test(NAME hil.latency_host COMMAND hil_latency_test --gtest_filter=HostTransport.*)
  set_tests_properties(hil.latency_host PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 300
                       ENVIRONMENT WTIM_HIL_ARTEFACT_DIR=${WTIM_HIL_OUT}/latency_host/artefacts
                       FIXTURES_REQUIRED wtim_hil_guest)

  # The rig check's own logic, on the host (label unit: quick, no guest).
  wtim_add_gtest(NAME hil_rig_headroom_test SOURCES rig_headroom_test.cpp LIBS wtim_hil_scenario_support LABELS unit)

  # After the scenarios: their reports joined into <build>/hil/report.{json,md}.
  add_test(NAME hil.report COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/hil/merge_reports.py" "${WTIM_HIL_OUT}")
  set_tests_properties(hil.report PROPERTIES LABELS hil FIXTURES_CLEANUP wtim_hil_guest SKIP_RETURN_CODE 77)
endif()
