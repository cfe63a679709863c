# Functional tier: firmware + in-memory bus + plant, in lockstep.
windhover_test(windhover_functional_tests
  SOURCES test_pid_baseline.cpp test_determinism.cpp test_flight_task.cpp test_neuro.cpp
    test_baselines.cpp test_mass_handover.cpp
    test_faults.cpp
  LIBS windhover_runner windhover_campaign windhover_candump
  LABELS functional)
