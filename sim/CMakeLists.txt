# wtim::sim: `wtim-node --sim`, the simulated plant (plant/) as a node::CanSource
# over an in-process socketpair, configured by the node config's [sim] table.
# A target of its own, so that wtim::node, the library a robot links, has no
# plant in it (checked below).
if(NOT TARGET wtim::node OR NOT TARGET wtim::plant)
  message(STATUS "sim: needs wtim::node and wtim::plant; skipping")
  return()
endif()
wtim_add_library(sim
  SOURCES src/sim_can_source.cpp
  PUBLIC wtim::node wtim::plant)

# The onboard library never links the simulator again.
get_target_property(_node_links wtim_node LINK_LIBRARIES)
foreach(_forbidden wtim::plant wtim_plant wtim::sim wtim_sim wtim::vehicle wtim_vehicle)
  if(_forbidden IN_LIST _node_links)
    message(FATAL_ERROR "wtim::node links ${_forbidden}: the onboard library must not contain a simulator "
                        "(put it behind node::CanSource in sim/)")
  endif()
endforeach()
