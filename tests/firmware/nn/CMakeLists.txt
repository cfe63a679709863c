# The fixed-size MLP and its Levenberg-Marquardt trainers (firmware/nn).
windhover_test(windhover_nn_tests
  SOURCES test_mlp.cpp test_lm_window.cpp test_lm_window_fit.cpp test_lm_batch.cpp
  LIBS windhover_nn
  LABELS unit)
