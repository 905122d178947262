# Soil-parameter estimation (issue 3): batch fit, online estimator, terrain
# classification, traction feed-forward and the linearised baseline.
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

wtim_add_library(estimator
  SOURCES
    src/free_parameters.cpp
    src/fit_sample.cpp
    src/sample_cost.cpp
    src/jacobian_memo.cpp
    src/prior.cpp
    src/noise_model.cpp
    src/input_noise.cpp
    src/errors_in_variables.cpp
    src/row_group_cost.cpp
    src/joint_theta_cost.cpp
    src/window_solver.cpp
    src/posterior.cpp
    src/sandwich.cpp
    src/score_test.cpp
    src/slip_correlation.cpp
    src/residual_stats.cpp
    src/fit_preparation.cpp
    src/batch_fit.cpp
    src/joint_fit.cpp
    src/multi_start.cpp
    src/fit_report.cpp
    src/joint_fit_report.cpp
    src/estimator_config.cpp
    src/sample_window.cpp
    src/sample_gate.cpp
    src/change_detector.cpp
    src/online_estimator.cpp
    src/soil_library.cpp
    src/classifier.cpp
    src/feed_forward.cpp
    src/feed_forward_table.cpp
    src/linearized_baseline.cpp
    src/solver_logging.cpp
  PUBLIC wtim::firmware wtim::config wtim::io Ceres::ceres nlohmann_json::nlohmann_json
  PACKAGES Ceres)
# data/soils.toml: the source tree's copy first, then the installed one.
target_compile_definitions(wtim_estimator PRIVATE
  WTIM_SOILS_SOURCE_PATH="${PROJECT_SOURCE_DIR}/data/soils.toml"
  WTIM_SOILS_INSTALL_PATH="${CMAKE_INSTALL_FULL_DATADIR}/wtim/soils.toml")
install(FILES ${PROJECT_SOURCE_DIR}/data/soils.toml DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim)
