# wtim-node end to end over LCM udpm in a private network namespace, with the
# real lcm-logger (label tools: skips without them unless WTIM_REQUIRE_TOOLS=1).
wtim_add_gtest(NAME node_e2e_test
  SOURCES node_e2e_test.cpp
  LIBS wtim::node wtim::plant wtim::sim
  LABELS slow tools)
add_dependencies(node_e2e_test wtim-node)
wtim_add_gtest(NAME node_tools_test
  SOURCES node_tools_test.cpp
  LIBS wtim::node wtim::plant
  LABELS slow tools)
add_dependencies(node_tools_test wtim-node wtim-plant)
