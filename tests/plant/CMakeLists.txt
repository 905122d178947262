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
