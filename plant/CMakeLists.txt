# wtim::plant: the simulated motor-controller plant (issues 4 and 5).  ODrive
# CAN Simple wheels on a truth soil computed with firmware_lib, the robot's
# other inputs, and fault injection between the plant and the bus.  Shared by
# `wtim-node --sim` and `wtim-plant`.
wtim_add_library(plant
  SOURCES
    src/plant_config.cpp
    src/plant_config_checks.cpp
    src/soil_table.cpp
    src/drive_profile.cpp
    src/drivetrain_inverse.cpp
    src/wheel_truth.cpp
    src/cyclic_message.cpp
    src/wheel_plant.cpp
    src/fault_injector.cpp
    src/truth_csv.cpp
  PUBLIC wtim::firmware wtim::config wtim::drivers)
