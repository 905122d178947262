# wtim-node: the onboard node (issue 4).  A thin main over wtim::node.
if(NOT TARGET wtim::node)
  return()
endif()
find_package(CLI11 REQUIRED)
add_executable(wtim-node main.cpp)
target_link_libraries(wtim-node PRIVATE wtim::node wtim::sim CLI11::CLI11 wtim_warnings)
install(TARGETS wtim-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/node/sim.toml DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim/node)
