# `cmake --install` into a scratch prefix, then build and run a tiny consumer
# project against it with find_package(wtim): proves the exported package.
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DWTIM_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWTIM_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWTIM_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch
                 -DWTIM_CONFIG_FILE=${PROJECT_SOURCE_DIR}/data/paper/table4_fjs1_wheel_a.toml
                 -DWTIM_PYTHON=${WTIM_PYTHON_EXECUTABLE}
                 -DWTIM_PYTHON_INSTALL_DIR=${WTIM_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS slow TIMEOUT 600)
