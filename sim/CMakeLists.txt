# wtim::sim: `wtim-node --sim`, the simulated plant (plant/) as a node::CanSource
# over an in-process socketpair, configured by the node config's [sim] table.
# A target of its own, so that wtim::node, the library a robot links, has no
# plant in it (checked below).
if(NOT TARGET wtim::plant OR NOT TARGET wtim::lcm_inputs)
  message(STATUS "sim: needs wtim::plant and wtim::lcm_inputs (LCM); skipping")
  return()
endif()
# The plant's readings as LCM input messages: for --sim and wtim-plant, no node.
add_library(wtim_plant_messages src/plant_messages.cpp)
add_library(wtim::plant_messages ALIAS wtim_plant_messages)
target_include_directories(wtim_plant_messages PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wtim_plant_messages PUBLIC wtim::plant wtim::lcm_inputs PRIVATE $<BUILD_INTERFACE:wtim_warnings>)
set_target_properties(wtim_plant_messages PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME plant_messages)
set_property(GLOBAL APPEND PROPERTY WTIM_EXPORTED_TARGETS wtim_plant_messages)
install(FILES include/wtim/sim/plant_messages.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wtim/sim)
if(NOT TARGET wtim::node)
  return()
endif()
wtim_add_library(sim
  SOURCES src/sim_can_source.cpp src/sim_settings.cpp
  PUBLIC wtim::node wtim::plant wtim_plant_messages)

# The onboard library never links the simulator again.
get_target_property(_node_links wtim_node LINK_LIBRARIES)
foreach(_forbidden wtim::plant wtim_plant wtim::sim wtim_sim wtim::vehicle wtim_vehicle)
  if(_forbidden IN_LIST _node_links)
    message(FATAL_ERROR "wtim::node links ${_forbidden}: the onboard library must not contain a simulator "
                        "(put it behind node::CanSource in sim/)")
  endif()
endforeach()
