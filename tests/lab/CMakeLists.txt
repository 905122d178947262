wtim_add_gtest(NAME lab_unit_test SOURCES lab_unit_test.cpp model_selection_test.cpp LIBS wtim::lab LABELS unit)
target_include_directories(lab_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
wtim_add_gtest(NAME lab_hidden_effect_test SOURCES lab_hidden_effect_test.cpp LIBS wtim::lab LABELS slow)
wtim_add_gtest(NAME lab_cmu_test SOURCES lab_cmu_test.cpp LIBS wtim::lab LABELS slow)
# The HTML report in headless Chromium (Debian chromium, python3-matplotlib); skips without chromium.
add_test(NAME lab_report_screenshot_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_screenshot_test.py $<TARGET_FILE:wtim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_screenshot)
set_tests_properties(lab_report_screenshot_test PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 300)
wtim_add_gtest(NAME lab_trench_bulldozing_test SOURCES trench_bulldozing_test.cpp LIBS wtim::estimator LABELS unit)
# ASan owns malloc, so the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  wtim_add_gtest(NAME lab_trench_bulldozing_alloc_test SOURCES trench_bulldozing_alloc_test.cpp
                 LIBS wtim::config wtim_test_allocation_hook LABELS unit alloc)
  target_include_directories(lab_trench_bulldozing_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
wtim_add_gtest(NAME lab_soil_tests_test SOURCES soil_tests_test.cpp LIBS wtim::lab LABELS unit)
wtim_add_gtest(NAME lab_plate_trial_spread_test SOURCES plate_trial_spread_test.cpp LIBS wtim::lab LABELS unit)
# wtim soil-tests end to end (the CLI, its JSON, the written config in wtim compare).
add_test(NAME lab_soil_tests_cli_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soil_tests_cli_test.py $<TARGET_FILE:wtim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/soil_tests_cli)
set_tests_properties(lab_soil_tests_cli_test PROPERTIES LABELS unit TIMEOUT 120)
