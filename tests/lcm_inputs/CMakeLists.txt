if(NOT TARGET wtim::plant_messages)
  return()
endif()
wtim_add_gtest(NAME lcm_inputs_test SOURCES input_messages_test.cpp LIBS wtim::plant_messages LABELS unit)
