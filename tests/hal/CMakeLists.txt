# hal/: the in-memory bus and its simulated clock, the SLCAN codec and port (pure code, on the
# host), the hex digits of the text protocols, the timer mode's tick stamp.
windhover_test(windhover_hal_tests
  SOURCES test_memory_bus.cpp test_slcan_codec.cpp test_slcan_port.cpp test_hex.cpp test_tick_stamp.cpp
  LIBS windhover_hal_mem windhover_hal_slcan
  LABELS unit)
