# Functional tier: firmware + in-memory bus + plant, in lockstep.
windhover_test(windhover_functional_tests
  SOURCES test_pid_baseline.cpp test_determinism.cpp test_flight_task.cpp test_neuro.cpp
    test_baselines.cpp test_mass_handover.cpp
    test_faults.cpp
  LIBS windhover_runner windhover_campaign windhover_candump
  LABELS functional)
# test_neuro.cpp reads the timing schedules' scenario files (tools/scenarios/timing).
target_compile_definitions(windhover_functional_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Issue 23: under 10 % frame loss, every trajectory, payload step: all three networks train
# and neuro's MSE_T stays within twice its loss-free flight's (12 windhover-sim flights).
add_test(NAME frame_loss_learning
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frame_loss_learning.py $<TARGET_FILE:windhover-sim>)
set_tests_properties(frame_loss_learning PROPERTIES LABELS "functional" TIMEOUT 300)
