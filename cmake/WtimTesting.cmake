# wtim_add_gtest(NAME name SOURCES ... [LIBS ...] [LABELS unit|slow|hil|mcu|alloc ...])
# One GoogleTest executable, registered with ctest under the given labels.
find_package(GTest REQUIRED)
include(GoogleTest)

function(wtim_add_gtest)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main wtim_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE
    WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WTIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    WTIM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  # PROPERTIES LABELS "a;b" would keep only "a": the list is applied from a
  # generated include, after discovery, instead.
  # One list variable per executable: with a shared name, a target whose
  # discovery had not run would label the tests of the one before it.
  gtest_discover_tests(${ARG_NAME} TEST_LIST ${ARG_NAME}_TESTS DISCOVERY_TIMEOUT 60)
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake")
  file(GENERATE OUTPUT "${labels_file}"
       CONTENT "if(${ARG_NAME}_TESTS)\n  set_tests_properties(\${${ARG_NAME}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()
