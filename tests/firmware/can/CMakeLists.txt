# firmware/can: the frame codec (DroneCAN, the E2E-protected sensor frames, the status frame)
# and docs/windhover.dbc against the signal table and a flight trace.
windhover_test(windhover_can_tests
  SOURCES
    test_dronecan.cpp
    test_esc_scaling.cpp
    test_e2e.cpp
    test_sensor_frames.cpp
    test_signal_hold.cpp
    test_status_frame.cpp
    test_dbc.cpp
  LIBS windhover_can windhover_safety
  LABELS unit)
# test_dbc.cpp reads docs/windhover.dbc from the source tree.
target_compile_definitions(windhover_can_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# docs/windhover.dbc against the bus, read by Debian's python3-canmatrix (a third-party DBC
# reader): every frame of a windhover-sim --trace has a message, every signal decodes to the
# CSV's true value within half its resolution. Fails when python3-canmatrix is missing
# (tools/setup-deps.sh installs it); Debian's interpreter, where the package lives.
add_test(NAME dbc_decodes_a_flight_trace
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_trace.py
          $<TARGET_FILE:windhover-sim> ${PROJECT_SOURCE_DIR}/docs/windhover.dbc
          ${CMAKE_CURRENT_BINARY_DIR}/dbc-trace
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dbc_decodes_a_flight_trace PROPERTIES LABELS "interop")

# DroneCAN multi-frame transfers and the sensor messages of issue 22 (firmware/can/transfer.*,
# dsdl_bits.*, sensor_messages.*); reference vectors from libcanard's tests and pydronecan
# (dronecan_reference.hpp, printed by dronecan_vectors.py).
windhover_test(windhover_can_multiframe_tests
  SOURCES
    test_dsdl_bits.cpp
    test_transfer.cpp
    test_sensor_messages.cpp
    test_bus_load.cpp
  LIBS windhover_can
  LABELS unit)
