# The onboard node (issue 4): CAN -> decoder -> wheel sample -> estimator ->
# LCM.  Wiring only: the physics is firmware_lib's, the estimation
# estimator's, the protocols drivers'.  Needs LCM (lcmtypes).  It links no
# simulator: --sim is wtim::sim (sim/), a node::CanSource.
if(NOT TARGET wtim_lcmtypes)
  message(STATUS "node: LCM not found; wtim::node and wtim-node skipped")
  return()
endif()
find_package(Boost 1.65 REQUIRED)  # header-only: boost.lockfree
find_package(Threads REQUIRED)

set(WTIM_NODE_SOURCES
  src/node_config.cpp
  src/channel_names.cpp
  src/console.cpp
  src/robot_inputs.cpp
  src/sample_builder.cpp
  src/sample_averager.cpp
  src/sample_aligner.cpp
  src/can_front_end.cpp
  src/messages.cpp
  src/estimation_loop.cpp
  src/lcm_bus.cpp
  src/can_reader.cpp
  src/can_source.cpp
  src/node.cpp
  src/replay.cpp
  src/drivetrain_calibration.cpp
  src/bus_probe.cpp
  src/fast_path.cpp
  src/feed_forward_tabulator.cpp
  src/real_time.cpp)
wtim_add_library(node
  SOURCES ${WTIM_NODE_SOURCES}
  PUBLIC wtim::firmware wtim::config wtim::estimator wtim::drivers wtim::lcmtypes wtim::lcm_inputs Boost::headers
         Threads::Threads
  PACKAGES Boost Threads)
target_compile_definitions(wtim_node PRIVATE
  WTIM_NODE_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/data/node/sim.toml"
  WTIM_NODE_INSTALL_CONFIG="${CMAKE_INSTALL_FULL_DATADIR}/wtim/node/sim.toml")
