wtim_add_gtest(NAME drivers_test
  SOURCES raw_frame_test.cpp fd_transport_test.cpp can_socket_test.cpp bus_event_test.cpp
          odrive_can_simple_test.cpp cia402_tpdo_test.cpp wheel_measurement_test.cpp candump_log_test.cpp
  LIBS wtim::drivers wtim::firmware
  LABELS unit)

# Each of these has its own folder, whose directory LABELS property adds the
# extra label to every discovered test in it: `ctest -LE alloc` excludes the
# allocation test from sanitizer builds, `ctest -L tools` runs the can-utils
# interop tests alone.
# ASan owns malloc: the allocation test is left out of sanitizer builds.
if(NOT WTIM_SANITIZE)
  add_subdirectory(alloc)
endif()
add_subdirectory(tools)
# The decoders' fuzz targets live with the other parsers' in tests/fuzz/.
