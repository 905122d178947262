# Runs as `cmake -P`: install, configure the consumer, build it, run it.
file(REMOVE_RECURSE "${WTIM_SCRATCH}")
set(prefix "${WTIM_SCRATCH}/prefix")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install "${WTIM_BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${WTIM_CONSUMER_SOURCE}" -B "${WTIM_SCRATCH}/build" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WTIM_SCRATCH}/build" -j2)
run("${WTIM_SCRATCH}/build/consumer" "${WTIM_CONFIG_FILE}")

# The Python package from the prefix, outside the source and build trees: it
# imports, finds the installed share/wtim (soils.toml), and solves.
if(WTIM_PYTHON AND WTIM_PYTHON_INSTALL_DIR)
  set(check [=[
import os, pathlib, sys
import wtim
prefix = pathlib.Path(sys.argv[1]).resolve()
assert pathlib.Path(wtim.__file__).resolve().is_relative_to(prefix), wtim.__file__
share = pathlib.Path(os.environ["WTIM_DATA_DIR"])
assert share == prefix / "share" / "wtim" and (share / "soils.toml").is_file(), share
m = wtim.Model.from_toml(sys.argv[2])
assert (m.solve([50.0, 64.68], 0.3).status == "ok").all()
print("python: wtim imported from", wtim.__file__, "with data in", share)
]=])
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/${WTIM_PYTHON_INSTALL_DIR}" --unset=WTIM_DATA_DIR
                          "${WTIM_PYTHON}" -c "${check}" "${prefix}" "${WTIM_CONFIG_FILE}"
                  WORKING_DIRECTORY "${WTIM_SCRATCH}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python package failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endif()
