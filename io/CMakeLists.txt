# Host-side formats: result records (JSON, CSV), measurement CSV, status messages.
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
wtim_add_library(io SOURCES src/status_message.cpp src/wheel_record.cpp src/measurement_csv.cpp src/parse_number.cpp src/row_slip.cpp src/lcm_log.cpp src/measurement_limits.cpp
                 PUBLIC wtim::firmware nlohmann_json::nlohmann_json PRIVATE fmt::fmt PACKAGES nlohmann_json fmt)
