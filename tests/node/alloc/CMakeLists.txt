wtim_add_gtest(NAME node_alloc_test
  SOURCES can_reader_alloc_test.cpp fast_path_alloc_test.cpp
  LIBS wtim::node wtim_test_allocation_hook
  LABELS unit alloc)
target_compile_definitions(node_alloc_test PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
