# Counts heap allocations in the decode paths after warm-up, with the
# project's one allocation hook (tests/support).  Label `alloc`, so that
# sanitizer builds (which replace the allocator) can exclude it.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME drivers_alloc_test
    SOURCES alloc_test.cpp
    LIBS wtim::drivers wtim_test_allocation_hook
    LABELS unit alloc)
endif()
