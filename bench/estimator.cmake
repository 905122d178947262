# The estimator's benchmark programs: each links wtim::estimator and the
# tests' synthetic-data headers (tests/support, tests/estimator), and finds
# data/ through WTIM_SOURCE_DIR.
function(wtim_add_estimator_benchmark name source)
  wtim_add_benchmark(${name} ${source})
  target_link_libraries(${name} PRIVATE wtim::estimator)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tests/estimator)
  target_compile_definitions(${name} PRIVATE WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# Estimator (issue 3): speed (online update with a 200-sample window, batch
# fit of 1000 samples) as Google Benchmarks, and with --accuracy the
# three-soil accuracy and online-convergence table of docs/estimator.md.
wtim_add_estimator_benchmark(bench_estimator estimator_bench.cpp)
# The change detector's false-alarm rate and detection delay (issue 16), in
# simulated time: hours of CPU, run by hand (docs/estimator.md).
wtim_add_estimator_benchmark(bench_change_detection change_detection_bench.cpp)
# The batch fit's heap per row (issue 14): run by hand, figures in docs/estimator.md.
wtim_add_estimator_benchmark(bench_fit_memory fit_memory_bench.cpp)
# Sigma calibration (issue 16, item 3): coverage of the truth by 1 and 2
# sigma, batch and online, over input-noise cells; run by hand (README).
wtim_add_estimator_benchmark(bench_calibration calibration_bench.cpp)
# Class-confidence and feed-forward calibration (issue 16, item 6): run by hand (README).
wtim_add_estimator_benchmark(bench_class_calibration class_calibration_bench.cpp)
# The joint fit (issue 15, item 3): the agreement test's false-alarm rate and
# power, and the joint sigma's coverage, over seeds; run by hand (docs/model_lab.md).
wtim_add_estimator_benchmark(bench_joint_fit joint_fit_bench.cpp)
