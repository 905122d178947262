# The lab's decision rule over seeds (issue 15, item 8): false and true
# recommendation rates; hours of CPU, resumable, run by hand (docs/model_lab.md).
add_executable(bench_lab_decisions lab_decision_bench.cpp)
target_link_libraries(bench_lab_decisions PRIVATE wtim::lab wtim_warnings)
target_include_directories(bench_lab_decisions PRIVATE ${PROJECT_SOURCE_DIR}/tests/lab)
target_compile_definitions(bench_lab_decisions PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
