# Tests of the simulated plant (issues 4 and 5): config, kinematics, the
# frames on the bus, the truth schedule, lifted mode, reboots, faults.
wtim_add_gtest(NAME plant_test
  SOURCES plant_config_test.cpp drive_profile_test.cpp wheel_plant_test.cpp plant_events_test.cpp
          fault_injector_test.cpp
  LIBS wtim::plant
  LABELS unit)

# ASan owns malloc: the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  add_subdirectory(alloc)
endif()

# The wtim-plant program: errors, a run to a candump log, LCM in a private
# network namespace (skipped where unshare or lcm-logger is missing, unless
# WTIM_REQUIRE_TOOLS=1).
if(TARGET wtim-plant)
  add_subdirectory(tool)
endif()
