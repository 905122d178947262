wtim_add_gtest(NAME wtim_cli_test SOURCES wtim_cli_test.cpp LIBS wtim::io)
add_dependencies(wtim_cli_test wtim)
target_include_directories(wtim_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
