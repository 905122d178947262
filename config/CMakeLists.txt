# TOML configuration -> model parameters (host side; the firmware has no parser).
find_package(tomlplusplus REQUIRED)
wtim_add_library(config SOURCES src/config_reader.cpp src/model_config.cpp src/hardware_facts.cpp
                 PUBLIC wtim::firmware tomlplusplus::tomlplusplus PACKAGES tomlplusplus)
