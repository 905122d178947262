# Estimator (issue 3): speed (online update with a 200-sample window, batch
# fit of 1000 samples) as Google Benchmarks, and with --accuracy the
# three-soil accuracy and online-convergence table of docs/estimator.md.
wtim_add_benchmark(bench_estimator estimator_bench.cpp)
target_link_libraries(bench_estimator PRIVATE wtim::estimator)
target_include_directories(bench_estimator PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tests/estimator)
target_compile_definitions(bench_estimator PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The change detector's false-alarm rate and detection delay (issue 16), in
# simulated time: hours of CPU, run by hand (docs/estimator.md).
wtim_add_benchmark(bench_change_detection change_detection_bench.cpp)
target_link_libraries(bench_change_detection PRIVATE wtim::estimator)
target_include_directories(bench_change_detection PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                          ${PROJECT_SOURCE_DIR}/tests/estimator)
target_compile_definitions(bench_change_detection PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The batch fit's heap per row (issue 14): run by hand, figures in docs/estimator.md.
wtim_add_benchmark(bench_fit_memory fit_memory_bench.cpp)
target_link_libraries(bench_fit_memory PRIVATE wtim::estimator)
target_include_directories(bench_fit_memory PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                    ${PROJECT_SOURCE_DIR}/tests/estimator)
target_compile_definitions(bench_fit_memory PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Sigma calibration (issue 16, item 3): coverage of the truth by 1 and 2
# sigma, batch and online, over input-noise cells; run by hand (README).
wtim_add_benchmark(bench_calibration calibration_bench.cpp)
target_link_libraries(bench_calibration PRIVATE wtim::estimator)
target_include_directories(bench_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                     ${PROJECT_SOURCE_DIR}/tests/estimator)
target_compile_definitions(bench_calibration PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Class-confidence calibration (issue 16, item 6): run by hand (README).
wtim_add_benchmark(bench_class_calibration class_calibration_bench.cpp)
target_link_libraries(bench_class_calibration PRIVATE wtim::estimator)
target_include_directories(bench_class_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                           ${PROJECT_SOURCE_DIR}/tests/estimator)
target_compile_definitions(bench_class_calibration PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
