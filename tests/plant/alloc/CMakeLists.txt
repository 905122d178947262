# step(), on_frame() and the fault injector allocate nothing once init() has run.
wtim_add_gtest(NAME plant_alloc_test SOURCES plant_alloc_test.cpp
               LIBS wtim::plant wtim_test_allocation_hook LABELS unit alloc)
target_include_directories(plant_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
