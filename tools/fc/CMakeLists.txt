# windhover-fc: firmware, its driver, the flags and the weights file; not the plant.
add_executable(windhover-fc main.cpp)
target_link_libraries(windhover-fc PRIVATE windhover_canproc windhover_canproc_fc windhover_cli
  windhover_faults windhover_failsafe_summary
  windhover_weights windhover_warnings)
