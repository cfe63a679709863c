# The parameter models and the neural estimators (firmware/estimation).
windhover_test(windhover_estimation_tests
  SOURCES test_parameter_models.cpp test_neural_estimator.cpp test_estimator_slot.cpp test_baseline_estimators.cpp
  LIBS windhover_estimation
  LABELS unit)
