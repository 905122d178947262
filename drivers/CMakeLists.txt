# wtim::drivers: SocketCAN transport, candump logs, motor-controller protocols
# (ODrive CAN Simple, CANopen CiA 402) and the drivetrain conversion to wheel
# quantities.  Knows nothing of soil.
wtim_add_library(drivers
  SOURCES
    src/unique_fd.cpp
    src/can_frame.cpp
    src/raw_frame.cpp
    src/fd_transport.cpp
    src/can_socket.cpp
    src/bus_event.cpp
    src/candump_log.cpp
    src/odrive_can_simple.cpp
    src/cia402_tpdo.cpp
    src/wheel_measurement.cpp)

# In the fuzzing tree (-DWTIM_FUZZ=ON) every library is instrumented: cmake/WtimOptions.cmake.
