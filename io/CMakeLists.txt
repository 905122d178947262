# Host-side formats: result records (JSON, CSV), measurement CSV, status messages.
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the provenance (Debian: libssl-dev)
wtim_add_library(io SOURCES src/status_message.cpp src/wheel_record.cpp src/measurement_csv.cpp src/parse_number.cpp src/row_slip.cpp src/lcm_log.cpp src/measurement_limits.cpp
                            src/provenance.cpp
                 PUBLIC wtim::firmware nlohmann_json::nlohmann_json PRIVATE fmt::fmt OpenSSL::Crypto
                 PACKAGES nlohmann_json fmt OpenSSL)

# The commit of the build, regenerated on every build (written only when it
# changes), for --version and the provenance of every JSON output.
set(_version_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_target(wtim_version_header
  COMMAND ${CMAKE_COMMAND} -D "SOURCE_DIR=${PROJECT_SOURCE_DIR}" -D "OUT=${_version_dir}/wtim/version.h"
          -P "${PROJECT_SOURCE_DIR}/cmake/gen_version.cmake"
  BYPRODUCTS "${_version_dir}/wtim/version.h"
  COMMENT "git commit for --version and provenance"
  VERBATIM)
add_dependencies(wtim_io wtim_version_header)
target_include_directories(wtim_io PRIVATE "${_version_dir}")
target_compile_definitions(wtim_io PRIVATE WTIM_VERSION="${PROJECT_VERSION}")
