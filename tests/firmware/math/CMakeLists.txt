# Unit tests of firmware/math's elementary functions (docs/floating-point.md): accuracy against
# a long double reference per function and domain, the edges.
windhover_test(windhover_elementary_tests
  SOURCES test_elementary.cpp
  LIBS windhover_math
  LABELS "unit;math")

