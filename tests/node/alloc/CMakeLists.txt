wtim_add_gtest(NAME node_alloc_test
  SOURCES can_reader_alloc_test.cpp
  LIBS wtim::node wtim_test_allocation_hook
  LABELS unit alloc)
