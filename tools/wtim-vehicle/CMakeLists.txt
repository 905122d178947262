# wtim-vehicle: scenario runner of the MuJoCo vehicle simulation (issue 7).
if(NOT TARGET wtim::vehicle)
  return()
endif()
find_package(CLI11 REQUIRED)
# The plots need python3-matplotlib, which is installed for Debian's own python3.
find_program(WTIM_VEHICLE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT WTIM_VEHICLE_PYTHON)
  set(WTIM_VEHICLE_PYTHON python3)
endif()
add_executable(wtim-vehicle main.cpp)
target_link_libraries(wtim-vehicle PRIVATE wtim::vehicle wtim::io CLI11::CLI11 wtim_warnings)
target_compile_definitions(wtim-vehicle PRIVATE
  WTIM_VEHICLE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/vehicle"
  WTIM_VEHICLE_PYTHON="${WTIM_VEHICLE_PYTHON}"
  WTIM_VEHICLE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_vehicle.py")
if(TARGET wtim::vehicle_hil)
  target_link_libraries(wtim-vehicle PRIVATE wtim::vehicle_hil)
  target_compile_definitions(wtim-vehicle PRIVATE WTIM_VEHICLE_HIL=1)
endif()
# Installed with its scenarios and the paper's wheel configs they name
# (relative paths: vehicle/ -> ../paper/), for the Python package's mobility
# Monte Carlo, which passes --config itself.
install(TARGETS wtim-vehicle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/vehicle ${PROJECT_SOURCE_DIR}/data/paper
        DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim FILES_MATCHING PATTERN "*.toml")
