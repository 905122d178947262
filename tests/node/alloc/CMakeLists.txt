wtim_add_gtest(NAME node_alloc_test
  SOURCES can_reader_alloc_test.cpp fast_path_alloc_test.cpp
  LIBS wtim::node wtim_test_allocation_hook
  LABELS unit alloc)
target_compile_definitions(node_alloc_test PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The fast-path thread over udpm, as the node publishes (see the test): in a
# private network namespace with a multicast route, as the e2e tests run.
add_test(NAME node_alloc.fast_path_thread_udpm
  COMMAND unshare -rn sh -c "ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec \"$0\" --gtest_filter=FastPathAllocation.TheFastPathThreadPublishesWithoutAllocating"
          $<TARGET_FILE:node_alloc_test>)
set_tests_properties(node_alloc.fast_path_thread_udpm PROPERTIES LABELS "unit;alloc"
  ENVIRONMENT "WTIM_FF_ALLOC_URL=udpm://239.255.76.67:7667?ttl=0")
