# firmware/safety: the failsafe state machine and the tick guard (unit tier).
windhover_test(windhover_safety_tests
  SOURCES test_failsafe.cpp test_tick_guard.cpp
  LIBS windhover_safety
  LABELS unit)
