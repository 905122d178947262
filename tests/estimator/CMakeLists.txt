# Tests of the estimator (issue 3).  Unit tests keep to a few seconds; the
# three-soil accuracy run is labelled slow.
wtim_add_gtest(NAME estimator_test
  SOURCES batch_fit_test.cpp online_estimator_test.cpp classifier_test.cpp feed_forward_test.cpp feed_forward_table_test.cpp change_detector_test.cpp score_test_test.cpp
          baseline_test.cpp free_parameters_test.cpp jacobian_memo_test.cpp row_group_cost_test.cpp posterior_test.cpp input_noise_test.cpp sandwich_test.cpp joint_fit_test.cpp slip_correlation_test.cpp
  LIBS wtim::estimator)
target_include_directories(estimator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_CURRENT_SOURCE_DIR})

wtim_add_gtest(NAME estimator_accuracy_test SOURCES accuracy_test.cpp LIBS wtim::estimator LABELS slow)
target_include_directories(estimator_accuracy_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support
                                                           ${CMAKE_CURRENT_SOURCE_DIR})
# Seed sweeps of the estimator's probabilities (tens of fits each).
wtim_add_gtest(NAME estimator_statistics_test SOURCES seed_statistics_test.cpp input_noise_coverage_test.cpp change_power_test.cpp score_test_statistics_test.cpp LIBS wtim::estimator LABELS slow)
target_include_directories(estimator_statistics_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support
                                                             ${CMAKE_CURRENT_SOURCE_DIR})

# ASan owns malloc, so the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME estimator_alloc_test SOURCES push_allocation_test.cpp
                 LIBS wtim::estimator wtim_test_allocation_hook LABELS unit alloc)
  target_include_directories(estimator_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support
                                                          ${CMAKE_CURRENT_SOURCE_DIR})
endif()
