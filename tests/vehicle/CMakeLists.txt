# Tests of the MuJoCo vehicle simulation (issue 7); skipped without MuJoCo.
if(NOT TARGET wtim::vehicle)
  return()
endif()

wtim_add_gtest(NAME vehicle_test SOURCES terrain_test.cpp wheel_force_test.cpp simulation_test.cpp progress_monitor_test.cpp
  LIBS wtim::vehicle)

wtim_add_gtest(NAME vehicle_scenario_test SOURCES scenario_test.cpp LIBS wtim::vehicle LABELS slow)

# ASan owns malloc, so the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME vehicle_alloc_test SOURCES allocation_test.cpp LIBS wtim::vehicle wtim_test_allocation_hook
                 LABELS unit alloc)
endif()

# Scenario 3: the rover as the plant of the onboard node (needs LCM and the node).
if(TARGET wtim::vehicle_hil)
  wtim_add_gtest(NAME vehicle_hil_replay_test SOURCES hil_replay_test.cpp LIBS wtim::vehicle wtim::node LABELS slow)
  add_dependencies(vehicle_hil_replay_test wtim-vehicle wtim-node)
  target_include_directories(vehicle_hil_replay_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  wtim_add_gtest(NAME vehicle_hil_test SOURCES hil_test.cpp LIBS wtim::vehicle_hil)
  if(NOT WTIM_SANITIZE)
    wtim_add_gtest(NAME vehicle_hil_alloc_test SOURCES hil_allocation_test.cpp
                   LIBS wtim::vehicle_hil wtim_test_allocation_hook LABELS unit alloc)
  endif()
endif()
