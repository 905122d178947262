include(WtimTesting)
if(NOT WTIM_SANITIZE)
  add_subdirectory(support)
endif()

# Each folder of tests mirrors the library it tests.
foreach(part firmware config io tools estimator lab api python drivers fuzz lcmtypes lcm_inputs plant node vehicle hil mcu install)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
