find_package(CLI11 REQUIRED)

file(READ "${PROJECT_SOURCE_DIR}/data/paper/table4_fjs1_wheel_a.toml" WTIM_EMBEDDED_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/paper/table4_fjs1_wheel_a.toml")
configure_file(embedded_default.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/embedded_default.cpp" @ONLY)

add_executable(wtim main.cpp cli_values.cpp eval_command.cpp sweep_command.cpp bench_command.cpp fit_command.cpp compare_command.cpp diagnose_command.cpp soil_tests_command.cpp
                    "${CMAKE_CURRENT_BINARY_DIR}/embedded_default.cpp")
target_include_directories(wtim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wtim PRIVATE wtim::api CLI11::CLI11 wtim_warnings)
# One translation unit for the subcommands: Debian's CLI11 (2.1) is header
# only, and each file that includes it compiled its whole library again
# (9 s per file under ASan, 4 s at -O2; 9 files).
set_target_properties(wtim PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
install(TARGETS wtim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
