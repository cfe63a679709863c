# tests for can: the frame codec (firmware/can) and the candump log (tools/common)
windhover_test(windhover_can_tests
  SOURCES
    test_dronecan.cpp
    test_esc_scaling.cpp
    test_e2e.cpp
    test_sensor_frames.cpp
    test_candump_log.cpp
    test_dbc.cpp
  LIBS windhover_can windhover_candump
  LABELS unit)
# test_dbc.cpp reads docs/windhover.dbc from the source tree.
target_compile_definitions(windhover_can_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
