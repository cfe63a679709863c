# firmware/control: the PID, the position laws (18)-(20), the attitude controller, the mixer,
# the hold's descent and the bumpless transfers.
windhover_test(windhover_control_tests
  SOURCES test_pid.cpp test_position_law.cpp test_mixer.cpp test_attitude_controller.cpp
          test_hold_descent.cpp test_bumpless.cpp
  LIBS windhover_control
  LABELS unit)
