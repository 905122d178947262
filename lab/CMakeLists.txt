# The model lab (issue 6): compare the model with measurements, find where it
# fails, rank candidate effects by cross-validated error, report; and the
# soil from the standard soil tests (plate sinkage, shear box / ring).
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
wtim_add_library(lab
  SOURCES src/catalogue.cpp src/residuals.cpp src/prediction_sigma.cpp src/diagnose.cpp src/model_selection.cpp src/report_json.cpp src/html_report.cpp
          src/soil_test_data.cpp src/soil_test_least_squares.cpp src/plate_sinkage_fit.cpp src/plate_trial_spread.cpp src/shear_test_fit.cpp
          src/soil_test_report.cpp
  PUBLIC wtim::estimator wtim::io nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt
  PACKAGES nlohmann_json fmt)
target_compile_definitions(wtim_lab PRIVATE
  WTIM_LAB_REPORT_SOURCE_PATH="${CMAKE_CURRENT_SOURCE_DIR}/report/make_report.py"
  WTIM_LAB_REPORT_INSTALL_PATH="${CMAKE_INSTALL_FULL_DATADIR}/wtim/make_report.py")
install(FILES report/make_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim)
