# tests for can: the frame codec (firmware/can) and the candump log (tools/lib/io)
windhover_test(windhover_can_tests
  SOURCES
    test_dronecan.cpp
    test_esc_scaling.cpp
    test_e2e.cpp
    test_sensor_frames.cpp
    test_status_frame.cpp
    test_candump_log.cpp
    test_dbc.cpp
  LIBS windhover_can windhover_candump windhover_safety
  LABELS unit)
# test_dbc.cpp reads docs/windhover.dbc from the source tree.
target_compile_definitions(windhover_can_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Interoperability with python-can (Debian python3-can), an independent candump implementation.
# Fails when python-can is not installed (tests/can/python_can.py): it never skips.
add_executable(windhover_candump_interop_tool candump_interop_tool.cpp)
target_link_libraries(windhover_candump_interop_tool PRIVATE windhover_can windhover_candump windhover_warnings)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME candump_python_can_interop
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_python_can.py
            $<TARGET_FILE:windhover_candump_interop_tool>
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(candump_python_can_interop PROPERTIES LABELS "interop")
endif()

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
