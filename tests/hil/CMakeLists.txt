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

# Fetches the kernel and builds the initramfs once, before any guest boots.
add_test(NAME hil.prepare_guest COMMAND "${WTIM_HIL_RUN}" --prepare)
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
