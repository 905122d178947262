# WTIM at every wheel of a multibody vehicle in MuJoCo (paper Section 4.3).
# MuJoCo from Debian (libmujoco-dev 2.2.2).  Its CMake config names
# /usr/include/libqhull_r/ in the target's include path, which only exists
# with libqhull-dev, although no MuJoCo header needs it; so the header and
# library are found directly.  Without MuJoCo the vehicle simulation is
# skipped, and with it its tests, tool and benchmark.
find_path(WTIM_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(WTIM_MUJOCO_LIBRARY NAMES mujoco)
if(NOT WTIM_MUJOCO_INCLUDE_DIR OR NOT WTIM_MUJOCO_LIBRARY)
  message(STATUS "wtim: MuJoCo not found (apt-get install libmujoco-dev): vehicle simulation skipped")
  return()
endif()
add_library(wtim_mujoco INTERFACE IMPORTED GLOBAL)
target_include_directories(wtim_mujoco INTERFACE ${WTIM_MUJOCO_INCLUDE_DIR})
target_link_libraries(wtim_mujoco INTERFACE ${WTIM_MUJOCO_LIBRARY})

add_library(wtim_vehicle src/terrain.cpp src/wheel_force.cpp src/vehicle_spec.cpp src/simulation.cpp
                         src/drawbar_pull.cpp src/run_outputs.cpp src/progress_monitor.cpp)
add_library(wtim::vehicle ALIAS wtim_vehicle)
set_target_properties(wtim_vehicle PROPERTIES EXPORT_NAME vehicle POSITION_INDEPENDENT_CODE ON)
target_include_directories(wtim_vehicle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wtim_vehicle PUBLIC wtim::firmware wtim::config PUBLIC wtim_mujoco PRIVATE
                      $<BUILD_INTERFACE:wtim_warnings>)

# Scenario 3 (issue 7): the rover as the plant of the onboard node.  Its
# drives' frames (plant's drivetrain inverse and cyclic schedule, drivers'
# ODrive encoders and candump writer) and its other sensors' LCM messages
# (wtim::lcm_inputs: the channel names and the one message builder).  Needs
# LCM; links no node.
if(TARGET wtim::lcm_inputs AND TARGET wtim::plant)
  add_library(wtim_vehicle_hil src/hil_drives.cpp src/hil_inputs.cpp src/hil_logs.cpp)
  add_library(wtim::vehicle_hil ALIAS wtim_vehicle_hil)
  target_link_libraries(wtim_vehicle_hil PUBLIC wtim::vehicle wtim::plant wtim::drivers wtim::lcm_inputs
                        PRIVATE $<BUILD_INTERFACE:wtim_warnings>)
else()
  message(STATUS "wtim: no onboard node (LCM): the vehicle's HIL scenario rover4-hil is skipped")
endif()
