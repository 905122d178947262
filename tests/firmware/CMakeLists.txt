find_package(Ceres REQUIRED)

wtim_add_gtest(NAME firmware_model_test
  SOURCES model_properties_test.cpp geometry_kinematics_test.cpp shear_law_test.cpp quadrature_test.cpp
          bad_input_test.cpp frames_test.cpp paper_behaviour_test.cpp effects_test.cpp
          effect_hooks_test.cpp param_table_test.cpp max_drawbar_test.cpp
  LIBS wtim::config)
target_include_directories(firmware_model_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)

wtim_add_gtest(NAME firmware_jet_test SOURCES jet_derivative_test.cpp LIBS wtim::config Ceres::ceres)
target_include_directories(firmware_jet_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)

wtim_add_gtest(NAME firmware_accuracy_test SOURCES accuracy_test.cpp LIBS wtim::config LABELS slow)
target_include_directories(firmware_accuracy_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)

# ASan owns malloc, so the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME firmware_alloc_test SOURCES allocation_test.cpp LIBS wtim::config wtim_test_allocation_hook
                 LABELS unit alloc)
  target_include_directories(firmware_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
endif()
