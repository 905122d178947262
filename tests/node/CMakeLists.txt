if(NOT TARGET wtim::node)
  return()
endif()
add_library(wtim_node_test_support STATIC node_test_support.cpp)
target_link_libraries(wtim_node_test_support PUBLIC wtim::node wtim::sim PRIVATE wtim_warnings)
target_compile_definitions(wtim_node_test_support PUBLIC WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wtim_node_test_support PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

wtim_add_gtest(NAME node_test
  SOURCES node_config_test.cpp robot_inputs_test.cpp pipeline_test.cpp calibration_test.cpp can_reader_test.cpp
          lcm_bus_test.cpp console_test.cpp messages_test.cpp bus_probe_test.cpp calibration_safety_test.cpp
          fast_path_test.cpp
  LIBS wtim_node_test_support
  LABELS unit)
wtim_add_gtest(NAME node_convergence_test
  SOURCES convergence_test.cpp
  LIBS wtim_node_test_support
  LABELS slow)
add_subdirectory(e2e)
# ASan owns malloc: the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  add_subdirectory(alloc)
endif()
