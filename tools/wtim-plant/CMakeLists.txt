# wtim-plant: the simulated plant on a real CAN interface, for HIL (issue 5).
if(NOT TARGET wtim::plant_messages)
  message(STATUS "wtim-plant: needs wtim::plant and LCM (wtim::plant_messages); skipping")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(wtim-plant main.cpp bus_sink.cpp lcm_inputs.cpp run_loop.cpp summary.cpp)
target_include_directories(wtim-plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wtim-plant PRIVATE wtim::plant wtim::plant_messages wtim::io wtim::lcmtypes CLI11::CLI11 nlohmann_json::nlohmann_json
                                         wtim_warnings)
install(TARGETS wtim-plant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# LCM's generated C++ encodes and decodes doubles through int64_t pointers
# (lcm_coretypes.h), which breaks under GCC's strict aliasing at -O2/-O3: the
# decoded doubles read 0.  Until wtim::lcmtypes carries the flag itself.
target_compile_options(wtim-plant PRIVATE -fno-strict-aliasing)
