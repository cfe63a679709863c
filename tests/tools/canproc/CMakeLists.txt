# The two-process drivers (tools/lib/canproc) on the in-memory bus with a simulated clock: no
# process, no CAN interface, no user-mode Linux.
windhover_test(windhover_canproc_tests
  SOURCES test_fc_driver.cpp test_plant_driver.cpp
  LIBS windhover_canproc_fc windhover_canproc_plant windhover_runner
  LABELS unit functional)

# windhover-faultproxy's relay between two in-memory buses.
windhover_test(windhover_fault_relay_tests
  SOURCES test_fault_relay.cpp
  LIBS windhover_faultproxy_relay windhover_hal_mem
  LABELS unit functional)
