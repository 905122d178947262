# The operations behind the `wtim` command line and the Python package: a
# config and a measurement table in, a report out (fit, compare, diagnose),
# and a fitted config written back.  One implementation for both front ends.
find_package(nlohmann_json 3 REQUIRED)
wtim_add_library(api
  SOURCES src/config_priors.cpp src/reference_prior.cpp src/fit_job.cpp src/compare_job.cpp src/diagnose_job.cpp src/row_loops.cpp
  PUBLIC wtim::config wtim::io wtim::estimator wtim::lab nlohmann_json::nlohmann_json
  PACKAGES nlohmann_json)
