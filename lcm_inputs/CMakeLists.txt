# wtim::lcm_inputs: the LCM channel names and the one builder of the node's
# input messages, beside lcmtypes and below everything that publishes them
# (the node, wtim::sim, wtim-plant, the vehicle's HIL logs).
if(NOT TARGET wtim::lcmtypes)
  return()
endif()
wtim_add_library(lcm_inputs SOURCES src/input_messages.cpp PUBLIC wtim::lcmtypes)
