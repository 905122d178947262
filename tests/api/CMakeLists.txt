wtim_add_gtest(NAME api_test SOURCES row_loops_test.cpp LIBS wtim::api)
target_compile_definitions(api_test PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ASan owns malloc, so the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME api_alloc_test SOURCES row_loops_alloc_test.cpp LIBS wtim::api wtim_test_allocation_hook
                 LABELS unit alloc)
  target_include_directories(api_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
  target_compile_definitions(api_alloc_test PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
