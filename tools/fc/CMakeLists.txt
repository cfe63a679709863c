# windhover-fc's command line, apart from the bus (tests/fuzz fuzzes it).
add_library(windhover_fc_options STATIC options.cpp)
target_link_libraries(windhover_fc_options PUBLIC windhover_cli windhover_canproc windhover_canproc_fc
  PRIVATE windhover_warnings)

# windhover-fc: firmware, its driver, the flags and the weights file; not the plant.
add_executable(windhover-fc main.cpp)
target_link_libraries(windhover-fc PRIVATE windhover_fc_options windhover_canproc windhover_canproc_fc windhover_cli
  windhover_faults windhover_failsafe_summary
  windhover_weights windhover_process_summary windhover_warnings)
