# The Python package's tests (pytest, Debian python3-pytest), one ctest per
# file under the label `python`, with /usr/bin/python3 and the build tree's
# package.  Skipped with a message when the package is not built.
if(NOT TARGET _wtim)
  message(STATUS "tests/python: the wtim Python package is not built; no Python tests")
  return()
endif()
execute_process(COMMAND ${WTIM_PYTHON_EXECUTABLE} -c "import pytest, pandas, numpy" RESULT_VARIABLE _no_pytest
                OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(STATUS "tests/python: ${WTIM_PYTHON_EXECUTABLE} lacks pytest, pandas or numpy "
                 "(Debian: python3-pytest python3-pandas); no Python tests")
  return()
endif()
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(test_file ${_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${WTIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS "python" TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${WTIM_PYTHON_DIR};WTIM_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1")
endforeach()

# The researcher's notebook (examples/notebook.py) runs as a script and writes its plots.
set(_nb_out "${CMAKE_CURRENT_BINARY_DIR}/notebook_out")
add_test(NAME python_notebook_example
         COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${WTIM_PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1
                 ${WTIM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/notebook.py --out ${_nb_out}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME python_notebook_plots
         COMMAND ${WTIM_PYTHON_EXECUTABLE} -c "import sys; d = open(sys.argv[1], 'rb').read(); sys.exit(0 if d.startswith(bytes([0x89, 0x50, 0x4e, 0x47])) and len(d) > 10000 else 1)"
                 ${_nb_out}/fitted_curves.png)
set_tests_properties(python_notebook_example PROPERTIES LABELS "python" TIMEOUT 600 FIXTURES_SETUP notebook)
set_tests_properties(python_notebook_plots PROPERTIES LABELS "python" FIXTURES_REQUIRED notebook)
