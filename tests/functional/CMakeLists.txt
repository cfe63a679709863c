# Functional tier: firmware + in-memory bus + plant, in lockstep.
windhover_test(windhover_functional_tests
  SOURCES test_pid_baseline.cpp test_determinism.cpp test_flight_task.cpp test_neuro.cpp
    test_baselines.cpp test_mass_handover.cpp test_bootstrap.cpp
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

# Issue 22: white sensor noise (3 cm of position, 0.3 degrees of attitude per sample) through
# the scenario file's [sensors] keys, every estimator, payload and wind step, two trajectories
# x seeds 1..2: every flight stable (no failsafe, no network reset) and MSE_T and MAX_T within
# 1.30 x the noise-free flight of the same seed (tools/scripts/campaign/noise_sweep.py; the
# full sweep and its table: docs/model.md, "PID discretisation").
add_test(NAME functional_sensor_noise
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/scripts/campaign/noise_sweep.py
          --bin $<TARGET_FILE_DIR:windhover-sim> --seeds 2 --jobs 2
          --trajectories helical-lemniscate,cyclic-helical --bound 1.30 --check)
set_tests_properties(functional_sensor_noise PROPERTIES LABELS "functional" TIMEOUT 120)

# The flight task's control and learning parts (docs/timing.md, "Pre-emptible learning"):
# equivalent to step(), a learning that falls behind, a control that pre-empts the learning.
windhover_test(windhover_learning_split_tests
  SOURCES test_learning_split.cpp
  LIBS windhover_runner
  LABELS functional)

# Flying on real sensors through the onboard EKF (firmware/app/nav_input.*, issue 22): the frame
# convention and noise-free flights checked against the plant's truth.
windhover_test(windhover_nav_flight_tests
  SOURCES test_nav_flight.cpp
  LIBS windhover_runner
  LABELS functional)

# Issue 22: the onboard EKF's consistency on the plant's own sensors, payload step, neuro,
# --sensors gnss, seeds 1..20 (windhover-navlog, tools/scripts/campaign/nav_consistency.py):
# the bounds are the script's BOUNDS, the measured values docs/estimator.md, "On the plant's
# sensors".
add_test(NAME nav_consistency
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/campaign/nav_consistency.py
          --bin $<TARGET_FILE_DIR:windhover-navlog> --seeds 20 --jobs 2 --check)
set_tests_properties(nav_consistency PROPERTIES LABELS "functional" TIMEOUT 600)

# The faults of the sensor models on real sensors (issue 22, docs/faults.md "Faults of the
# sensors"): per kind, what the EKF and the failsafe do, through the fault campaign's own flights.
windhover_test(windhover_sensor_fault_tests
  SOURCES test_sensor_faults.cpp
  LIBS windhover_fault_campaign
  LABELS functional)
