# Functional tier: firmware + in-memory bus + plant, in lockstep.
windhover_test(windhover_functional_tests
  SOURCES test_pid_baseline.cpp test_determinism.cpp test_flight_task.cpp test_neuro.cpp
    test_baselines.cpp test_mass_handover.cpp
    test_faults.cpp
  LIBS windhover_runner windhover_campaign windhover_candump
  LABELS functional)
# test_neuro.cpp reads the timing schedules' scenario files (tools/scenarios/timing).
target_compile_definitions(windhover_functional_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Flying on real sensors through the onboard EKF (firmware/app/nav_input.*, issue 22): the frame
# convention and noise-free flights checked against the plant's truth.
windhover_test(windhover_nav_flight_tests
  SOURCES test_nav_flight.cpp
  LIBS windhover_runner
  LABELS functional)
