# firmware/trajectory: the paper's six references (25)-(30) and their components.
windhover_test(windhover_trajectory_tests
  SOURCES test_trajectory.cpp test_trajectory_components.cpp
  LIBS windhover_trajectory
  LABELS unit)
